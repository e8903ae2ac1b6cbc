// A small world built by hand for the output tests: a static floor, three
// boxes, a sphere and an L-shaped compound of two boxes, each with its own
// colour and one sharing a shape with another, moved along known closed-form
// motions so that every frame's pose is known exactly.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "oba/geometry/rotation.h"
#include "oba/world/world.h"

namespace oba::test {

inline int add_shape(World& world, std::vector<ConvexPart> parts) {
  Result<Shape> shape = Shape::build(std::move(parts));
  EXPECT_TRUE(shape.ok()) << shape.error();
  world.shapes.push_back(std::move(shape).value());
  return static_cast<int>(world.shapes.size() - 1);
}

inline World make_test_world() {
  World world;
  world.name = "io test";
  world.settings.frame_time = 1.0 / 30.0;
  world.settings.frames = 12;
  world.materials.push_back(Material{});

  const int floor = add_shape(world, {ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(5, 5, 0.5)))});
  const int cube = add_shape(world, {ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 0.5, 0.5)))});
  const int slab = add_shape(world, {ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.6, 0.3, 0.1)))});
  const int ball = add_shape(world, {ConvexPart::make_sphere(Vec3::Zero(), 0.4)});
  const int ell = add_shape(world, {ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(1.0, 0.25, 0.25))),
                                    ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.25, 0.25, 1.0)).transformed(
                                        Pose{Vec3(0.75, 0, 1.25), Quat::Identity()}))});

  auto add_body = [&](const std::string& name, BodyKind kind, int shape, const Vec3& color, const Vec3& x,
                      const Quat& q) {
    Body b;
    b.name = name;
    b.kind = kind;
    b.shape = shape;
    b.material = 0;
    b.color = color;
    b.x = x;
    b.q = q;
    world.assign_mass(b);
    world.bodies.push_back(b);
  };
  add_body("floor", BodyKind::kStatic, floor, Vec3(0.5, 0.5, 0.5), Vec3(0.1, -0.2, -0.5),
           Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ())));
  add_body("cube a", BodyKind::kDynamic, cube, Vec3(0.9, 0.2, 0.1), Vec3(0, 0, 2), Quat::Identity());
  add_body("cube \"b\", the second", BodyKind::kDynamic, cube, Vec3(0.9, 0.2, 0.1), Vec3(2, 0, 2),
           Quat(Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized())));
  add_body("slab", BodyKind::kDynamic, slab, Vec3(0.1, 0.6, 0.9), Vec3(-2, 1, 3), Quat::Identity());
  add_body("ball", BodyKind::kDynamic, ball, Vec3(1.0, 0.8, 0.0), Vec3(0, 2, 1), Quat::Identity());
  add_body("ell", BodyKind::kDynamic, ell, Vec3(0.3, 0.3, 0.3), Vec3(-1, -2, 2),
           Quat(Eigen::AngleAxisd(-1.0, Vec3::UnitX())));
  return world;
}

// Moves every dynamic body to frame `frame` of a known motion: a parabola
// under gravity and a steady spin fast enough (up to 10.5 rad/s) to pass a
// half turn. The quaternion is kept with w ≥ 0, as an integrator that
// canonicalises it would, so its sign jumps there: the .glb must smooth that.
inline void move_to_frame(World& world, const World& start, int frame) {
  const double t = frame * world.settings.frame_time;
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    Body& b = world.bodies[i];
    const Body& b0 = start.bodies[i];
    if (!b.is_dynamic()) continue;
    const Vec3 v0(0.5 * static_cast<double>(i), -0.3, 2.0);
    const Vec3 omega = Vec3(1.0 + static_cast<double>(i), -2.0, 0.5 * static_cast<double>(i)).normalized() *
                       (3.0 + 1.5 * static_cast<double>(i));
    b.x = b0.x + v0 * t + 0.5 * world.settings.gravity * t * t;
    b.q = (quat_from_rotation_vector(omega * t) * b0.q).normalized();
    if (b.q.w() < 0.0) b.q.coeffs() = -b.q.coeffs();
    b.p = b.mass * (v0 + world.settings.gravity * t);
    b.l = b.inertia_world() * omega;
  }
  world.frame = frame;
  world.time = t;
}

// The folders made by fresh_dir, removed when the test program ends.
inline struct ScratchDirs {
  std::vector<std::filesystem::path> dirs;
  ~ScratchDirs() {
    std::error_code ignored;
    for (const std::filesystem::path& d : dirs) std::filesystem::remove_all(d, ignored);
  }
} scratch_dirs;

// A fresh empty folder under the test temporary directory, named after the
// process too, so that the Release and ASan suites may run at once.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("oba_io_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  scratch_dirs.dirs.push_back(dir);
  return dir;
}

}  // namespace oba::test
