// Small worlds built in code for the simulation tests.
#pragma once

#include "oba/world/world.h"

namespace oba::test {

// A world with one material (the paper's wood: μ = ε = 0.3, 800 kg/m³) and
// no bodies; gravity as given.
inline World empty_world(const Vec3& gravity = Vec3(0, 0, -10)) {
  World w;
  w.settings.gravity = gravity;
  w.materials.push_back(Material{"wood", 0.3, 0.3, 800.0});
  return w;
}

// Adds a dynamic body of `shape` at pose (x, q) and returns its index.
inline int add_body(World& w, Shape shape, const Vec3& x, const Quat& q = Quat::Identity()) {
  w.shapes.push_back(std::move(shape));
  Body b;
  b.name = "body" + std::to_string(w.bodies.size());
  b.shape = static_cast<int>(w.shapes.size()) - 1;
  b.material = 0;
  b.x = x;
  b.q = q;
  w.assign_mass(b);
  w.bodies.push_back(b);
  return static_cast<int>(w.bodies.size()) - 1;
}

// Adds a dynamic box body of half extents `half` at `x` and returns its index.
inline int add_box(World& w, const Vec3& half, const Vec3& x, const Quat& q = Quat::Identity()) {
  const int i = add_body(w, Shape::build({ConvexPart::make_polyhedron(ConvexPolyhedron::box(half))}).value(), x, q);
  w.bodies[static_cast<size_t>(i)].name = "box" + std::to_string(i);
  return i;
}

}  // namespace oba::test
