// A rigid body (paper section 2.1).
//
// The state of a dynamic body is its position x (the centre of mass), its
// orientation R (a unit quaternion), its linear momentum p and its angular
// momentum l, both in world coordinates: torque-free flight conserves l
// exactly, so it is the quantity kept. Velocities follow: v = p/m and
// ω = R I⁻¹ Rᵀ l with I the inertia tensor in body coordinates.
#pragma once

#include <string>

#include "oba/geometry/pose.h"
#include "oba/geometry/types.h"

namespace oba {

enum class BodyKind {
  kDynamic,   // moved by the simulation
  kStatic,    // never moves; infinite mass
  kAnimated,  // follows a keyframed path; infinite mass for everything it touches
};

// "dynamic", "static" or "animated": the kind's name in the scene format
// (docs/scene-format.md), which `oba info` and Python report.
constexpr const char* to_string(BodyKind kind) {
  switch (kind) {
    case BodyKind::kDynamic:
      return "dynamic";
    case BodyKind::kStatic:
      return "static";
    case BodyKind::kAnimated:
      return "animated";
  }
  return "?";
}

struct Body {
  std::string name;
  BodyKind kind = BodyKind::kDynamic;
  int shape = -1;     // index into World::shapes
  int material = -1;  // index into World::materials
  int path = -1;      // kAnimated: index into World::paths
  Vec3 color = Vec3(0.8, 0.8, 0.8);  // linear RGB in [0, 1]

  // State.
  Vec3 x = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 p = Vec3::Zero();  // kDynamic: linear momentum
  Vec3 l = Vec3::Zero();  // kDynamic: angular momentum (world)
  Vec3 kinematic_v = Vec3::Zero();      // kAnimated: velocity along its path
  Vec3 kinematic_omega = Vec3::Zero();  // kAnimated: angular velocity along its path
  // Accelerations of section 3.2.2 that bend the next frame's trajectory;
  // gravity alone until contacts say otherwise.
  Vec3 a = Vec3::Zero();
  Vec3 alpha = Vec3::Zero();

  // Mass properties (kDynamic; zero inverses for the others).
  double mass = 0.0;
  double inv_mass = 0.0;
  Mat3 inertia = Mat3::Zero();      // body coordinates, about the centre of mass
  Mat3 inv_inertia = Mat3::Zero();  // body coordinates

  bool is_dynamic() const { return kind == BodyKind::kDynamic; }
  Pose pose() const { return Pose{x, q}; }
  Mat3 rotation() const { return q.toRotationMatrix(); }

  Vec3 velocity() const { return is_dynamic() ? Vec3(inv_mass * p) : kinematic_v; }
  Vec3 angular_velocity() const {
    if (!is_dynamic()) return kinematic_omega;
    const Mat3 r = rotation();
    return r * (inv_inertia * (r.transpose() * l));
  }
  // The velocity of the body's material point at world `point`: v + ω × r.
  Vec3 point_velocity(const Vec3& point) const { return velocity() + angular_velocity().cross(point - x); }
  // The world inverse inertia R I⁻¹ Rᵀ (zero for static and animated bodies).
  Mat3 inv_inertia_world() const {
    const Mat3 r = rotation();
    return r * inv_inertia * r.transpose();
  }
  Mat3 inertia_world() const {
    const Mat3 r = rotation();
    return r * inertia * r.transpose();
  }
  double kinetic_energy() const {
    if (!is_dynamic()) return 0.0;
    return 0.5 * inv_mass * p.squaredNorm() + 0.5 * l.dot(angular_velocity());
  }
};

}  // namespace oba
