// What a scene is built from in code (public API, docs/library.md): typed ids
// and the definitions of shapes, bodies, paths and joints, each field with
// its default, its unit and its range. A scene file's entries
// (docs/scene-format.md) are read into the same definitions, so a world built
// in code and one loaded from JSON are built by the same code
// (scene/scene_builder.h).
//
// Units are SI: metres, kilograms, seconds, radians. Positions and
// directions are in world coordinates, z up, unless a field says otherwise.
#pragma once

#include <compare>
#include <filesystem>
#include <string>
#include <vector>

#include "oba/geometry/pose.h"
#include "oba/geometry/types.h"
#include "oba/world/animated_path.h"
#include "oba/world/body.h"

namespace oba {

// An index into one of a scene's lists, typed so that a body cannot be
// passed where a shape is meant. A default id names nothing.
template <typename Tag>
struct Id {
  int index = -1;

  bool valid() const { return index >= 0; }
  friend auto operator<=>(const Id&, const Id&) = default;
};

using MaterialId = Id<struct MaterialTag>;
using ShapeId = Id<struct ShapeTag>;
using PathId = Id<struct PathTag>;
using BodyId = Id<struct BodyTag>;
using JointId = Id<struct JointTag>;

// One convex part of a shape (section 3.4), in the shape's own frame. The
// factories below set the fields each kind reads; the others are ignored.
struct PartDef {
  enum class Kind { kBox, kPrism, kSphere, kHull, kObj, kStl };

  Kind kind = Kind::kBox;
  Vec3 half_extents = Vec3::Constant(0.05);  // kBox: m, each in (0, 1e6]
  int sides = 6;                             // kPrism: a regular polygon of 3 to 1000 sides
  double radius = 0.05;                      // kPrism (of its corners), kSphere: m, in (0, 1e6]
  double half_height = 0.05;                 // kPrism: m, in (0, 1e6]
  std::vector<Vec3> points{};                // kHull: m, at most 20000, within ±1e6
  // kObj, kStl: the mesh file; relative paths are resolved against the
  // scene's folder (the current folder for a scene built in code). Each of
  // its objects or solids becomes one part, simulated as its convex hull.
  std::filesystem::path file{};
  double scale = 1.0;  // kObj, kStl: applied to the file's coordinates, > 0
  Pose pose{};         // the part in the shape's frame (unit quaternion)

  static PartDef box(const Vec3& half_extents, const Pose& pose = {});
  static PartDef prism(int sides, double radius, double half_height, const Pose& pose = {});
  static PartDef sphere(double radius, const Pose& pose = {});
  static PartDef hull(std::vector<Vec3> points, const Pose& pose = {});
  // An OBJ file, or an STL file when the name ends in .stl (any case).
  static PartDef mesh(std::filesystem::path file, double scale = 1.0, const Pose& pose = {});
};

// A shape: one convex part, or the rigid union of several (a compound,
// section 3.4). The body frame is moved to the union's centre of mass; a
// body's pose places the shape's own frame, the one its parts are given in.
struct ShapeDef {
  std::vector<PartDef> parts{};  // 1 to 1000

  static ShapeDef box(const Vec3& half_extents) { return {{PartDef::box(half_extents)}}; }
  static ShapeDef sphere(double radius) { return {{PartDef::sphere(radius)}}; }
  static ShapeDef hull(std::vector<Vec3> points) { return {{PartDef::hull(std::move(points))}}; }
  static ShapeDef mesh(std::filesystem::path file, double scale = 1.0) {
    return {{PartDef::mesh(std::move(file), scale)}};
  }
  static ShapeDef compound(std::vector<PartDef> parts) { return {std::move(parts)}; }
};

// The keyframed path of an animated body: poses of its shape's own frame at
// strictly increasing times (s), at least one; it holds still before the
// first and after the last (world/animated_path.h).
struct PathDef {
  std::vector<Keyframe> keys{};
  Interpolation interpolation = Interpolation::kLinear;
};

struct BodyDef {
  // Unique within the scene, not empty: outputs and messages name the body
  // by it. Left empty, it is "body<index>".
  std::string name{};
  BodyKind kind = BodyKind::kDynamic;
  ShapeId shape{};        // required
  MaterialId material{};  // required (its density gives a dynamic body's mass)
  PathId path{};          // kAnimated only, required there
  // Where the shape's own frame is at the start, not the centre of mass;
  // coordinates within ±1e6 m. kDynamic and kStatic (an animated body's
  // comes from its path).
  Pose pose{};
  Vec3 velocity = Vec3::Zero();          // kDynamic: m/s of the centre of mass, finite
  Vec3 angular_velocity = Vec3::Zero();  // kDynamic: rad/s, world axes, finite
  Vec3 color = Vec3(0.8, 0.8, 0.8);      // linear RGB, each in [0, 1]
};

// A joint (section 3.3): `point`, in world coordinates at the start, stays
// common to both bodies, or to `a` and the world when `b` names no body.
// At least one of the two must be dynamic.
struct JointDef {
  BodyId a{};
  BodyId b{};  // a default id: the world
  Vec3 point = Vec3::Zero();  // m, within ±1e6
};

}  // namespace oba
