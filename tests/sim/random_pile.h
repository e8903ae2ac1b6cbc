// Random piles: boxes, random convex polyhedra, compounds (jacks) and
// spheres dropped into a container, checked after every frame for overlap
// by the narrow phase's independent test, and for finite state.
#pragma once

#include <gtest/gtest.h>

#include <random>

#include "oba/collision/close_pairs.h"
#include "oba/sim/simulation.h"
#include "test_world.h"

namespace oba::test {


inline int add_static_box(World& w, const Vec3& half, const Vec3& x) {
  const int i = add_box(w, half, x);
  w.bodies[i].kind = BodyKind::kStatic;
  w.assign_mass(w.bodies[i]);
  return i;
}

// A 4 x 4 m container with a floor and four walls, and `count` bodies of
// random kinds on a grid of cells above it, so that none overlap at the start.
inline World random_pile(int seed, int count) {
  std::mt19937_64 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  World w = empty_world();
  add_static_box(w, Vec3(2.5, 2.5, 0.25), Vec3(0, 0, -0.25));
  add_static_box(w, Vec3(0.25, 2.5, 3.0), Vec3(-2.25, 0, 3.0));
  add_static_box(w, Vec3(0.25, 2.5, 3.0), Vec3(2.25, 0, 3.0));
  add_static_box(w, Vec3(2.0, 0.25, 3.0), Vec3(0, -2.25, 3.0));
  add_static_box(w, Vec3(2.0, 0.25, 3.0), Vec3(0, 2.25, 3.0));
  const double cell = 0.8;  // every body fits in a ball of radius 0.35
  for (int i = 0; i < count; ++i) {
    const Vec3 x(-1.2 + cell * (i % 4), -1.2 + cell * ((i / 4) % 4), 0.5 + cell * (i / 16));
    const Quat q = Quat::UnitRandom();
    const int kind = static_cast<int>(u(rng) * 4.0);
    std::vector<ConvexPart> parts;
    if (kind == 0) {
      parts.push_back(ConvexPart::make_polyhedron(
          ConvexPolyhedron::box(Vec3(0.1 + 0.12 * u(rng), 0.1 + 0.12 * u(rng), 0.1 + 0.12 * u(rng)))));
    } else if (kind == 1) {
      std::vector<Vec3> cloud;
      for (int k = 0; k < 12; ++k) cloud.push_back(0.3 * Vec3::Random().normalized() * (0.6 + 0.4 * u(rng)));
      parts.push_back(ConvexPart::make_polyhedron(ConvexPolyhedron::from_points(cloud).value()));
    } else if (kind == 2) {
      for (int axis = 0; axis < 3; ++axis) {
        Vec3 half = Vec3::Constant(0.06);
        half[axis] = 0.3;
        parts.push_back(ConvexPart::make_polyhedron(ConvexPolyhedron::box(half)));
      }
    } else {
      parts.push_back(ConvexPart::make_sphere(Vec3::Zero(), 0.12 + 0.15 * u(rng)));
    }
    add_body(w, Shape::build(std::move(parts)).value(), x, q);
  }
  return w;
}

inline void run_piles(int scenes, int min_bodies, int max_bodies, int frames) {
  for (int seed = 0; seed < scenes; ++seed) {
    const int count = min_bodies + (max_bodies - min_bodies) * seed / std::max(1, scenes - 1);
    World w = random_pile(seed, count);
    ASSERT_TRUE(collision::find_overlaps(w, 0.0).empty()) << "scene " << seed << " starts overlapping";
    Simulation sim(w);
    for (int f = 1; f <= frames; ++f) {
      sim.step();
      for (const Body& b : w.bodies) ASSERT_TRUE(b.x.allFinite() && b.q.coeffs().allFinite());
      for (const auto& o : collision::find_overlaps(w, 1e-6)) {
        ADD_FAILURE() << "scene " << seed << " frame " << f << ": " << w.bodies[o.body_a].name << " and "
                      << w.bodies[o.body_b].name << " overlap by " << o.depth;
      }
    }
  }
}

}  // namespace oba::test
