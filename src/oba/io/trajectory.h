// The trajectory file of `oba run`: every body's state after every frame.
//
// A CSV file (docs/outputs.md), in the scene's own coordinates (z up, SI):
//
//   # oba-trajectory version=1 bodies=N
//   frame,time,body,name,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,px,py,pz,lx,ly,lz
//   0,0,0,floor,0,0,-0.5,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0
//   ...
//
// one row per body per frame, bodies in World order. The state of section 2.1
// is x, q, p and l; v = p/m and ω = R I⁻¹ Rᵀ l are derived and given for
// whoever plots the file. Numbers are exact (they read back to the same
// doubles), so a run can be compared or resumed bit for bit.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "oba/geometry/types.h"

namespace oba {

inline constexpr std::string_view kTrajectoryMagic = "# oba-trajectory";
inline constexpr int kTrajectoryVersion = 1;
inline constexpr std::array<std::string_view, 23> kTrajectoryColumns = {
    "frame", "time", "body", "name", "x",  "y",  "z",  "qw", "qx", "qy", "qz", "vx",
    "vy",    "vz",   "wx",   "wy",   "wz", "px", "py", "pz", "lx", "ly", "lz"};

// One body at one frame.
struct BodySample {
  Vec3 x = Vec3::Zero();      // centre of mass, m
  Quat q = Quat::Identity();  // body to world, as the simulation holds it
  Vec3 v = Vec3::Zero();      // m/s
  Vec3 omega = Vec3::Zero();  // rad/s, world coordinates
  Vec3 p = Vec3::Zero();      // kg m/s (zero for static and animated bodies)
  Vec3 l = Vec3::Zero();      // kg m²/s, world coordinates (likewise)
};

struct TrajectoryFrame {
  int frame = 0;      // World::frame: frames completed
  double time = 0.0;  // World::time, s
  std::vector<BodySample> bodies;
};

struct Trajectory {
  size_t body_count = 0;           // from the first line
  std::vector<std::string> names;  // one per body; empty while no frame is complete
  std::vector<TrajectoryFrame> frames;
};

}  // namespace oba
