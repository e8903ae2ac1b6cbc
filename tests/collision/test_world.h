// Small worlds for the collision tests: bodies of given parts and poses.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "oba/world/world.h"

namespace oba::testing {

// Adds a body of `parts` (in the body frame: the shape's centre of mass
// shifts them, so positions are of the centre of mass) to `world`.
inline int add_body(World& world, std::vector<ConvexPart> parts, const Pose& pose,
                    BodyKind kind = BodyKind::kDynamic) {
  if (world.materials.empty()) world.materials.push_back(Material{});
  auto shape = Shape::build(std::move(parts));
  EXPECT_TRUE(shape.ok()) << shape.error();
  world.shapes.push_back(std::move(shape).value());
  Body body;
  body.name = "body" + std::to_string(world.bodies.size());
  body.kind = kind;
  body.shape = static_cast<int>(world.shapes.size()) - 1;
  body.material = 0;
  body.x = pose.position;
  body.q = pose.orientation;
  world.assign_mass(body);
  world.bodies.push_back(body);
  return static_cast<int>(world.bodies.size()) - 1;
}

inline ConvexPart box_part(const Vec3& half) { return ConvexPart::make_polyhedron(ConvexPolyhedron::box(half)); }

}  // namespace oba::testing
