// Random piles: boxes, random convex polyhedra, compounds (jacks) and
// spheres dropped into a container, checked after every frame for overlap
// by the narrow phase's independent test, and for finite state.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "oba/collision/close_pairs.h"
#include "oba/sim/frame_loop.h"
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
// Every random choice comes from the seed's own generator (not Eigen's
// Random, which draws from the global std::rand), so that a scene is the same
// whichever scenes were built before it in the process: each seed can run as
// its own test.
inline World random_pile(int seed, int count) {
  std::mt19937_64 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  World w = empty_world();
  add_static_box(w, Vec3(2.5, 2.5, 0.25), Vec3(0, 0, -0.25));
  add_static_box(w, Vec3(0.25, 2.5, 3.0), Vec3(-2.25, 0, 3.0));
  add_static_box(w, Vec3(0.25, 2.5, 3.0), Vec3(2.25, 0, 3.0));
  add_static_box(w, Vec3(2.0, 0.25, 3.0), Vec3(0, -2.25, 3.0));
  add_static_box(w, Vec3(2.0, 0.25, 3.0), Vec3(0, 2.25, 3.0));
  const double cell = 0.8;  // every body fits in a ball of radius 0.35
  for (int i = 0; i < count; ++i) {
    const Vec3 x(-1.2 + cell * (i % 4), -1.2 + cell * ((i / 4) % 4), 0.5 + cell * (i / 16));
    // Normalised Gaussian vectors are uniform on the sphere (directions) and
    // on the unit quaternions (orientations).
    const Quat q = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
    const int kind = static_cast<int>(u(rng) * 4.0);
    std::vector<ConvexPart> parts;
    if (kind == 0) {
      parts.push_back(ConvexPart::make_polyhedron(
          ConvexPolyhedron::box(Vec3(0.1 + 0.12 * u(rng), 0.1 + 0.12 * u(rng), 0.1 + 0.12 * u(rng)))));
    } else if (kind == 1) {
      std::vector<Vec3> cloud;
      for (int k = 0; k < 12; ++k) {
        const Vec3 direction = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
        cloud.push_back(0.3 * direction * (0.6 + 0.4 * u(rng)));
      }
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

// Scene `seed` of a set of `scenes` has a body count spread evenly from
// `min_bodies` (the first) to `max_bodies` (the last).
inline int pile_size(int seed, int scenes, int min_bodies, int max_bodies) {
  return min_bodies + (max_bodies - min_bodies) * seed / std::max(1, scenes - 1);
}

// Runs one pile for `frames` frames, failing on non-finite state and on any
// overlap after any frame. With `fail_on_recovery`, a frame whose stages
// needed a recovery (FrameStats::warnings: a QP the solver gave up on, the
// position loop falling back to the frame's start) fails too and stops the
// scene, and so do three frames in a row that stop at the position loop's
// iteration cap: a pile whose position loop has stopped converging no longer
// moves. A lone frame at the cap is a slowly converging loop whose best
// iterate (overlap-free, checked here) is kept, which the position update
// reports and this allows.
// Returns, over the dynamic bodies, the fewest frames that a body ended in
// contact with something: what tells that the run was long enough for the
// whole pile to be in contact, not just its lower layers.
inline int run_pile(int seed, int count, int frames, bool fail_on_recovery) {
  World w = random_pile(seed, count);
  const std::string scene = "scene " + std::to_string(seed) + " (" + std::to_string(count) + " bodies)";
  if (!collision::find_overlaps(w, 0.0).empty()) {
    ADD_FAILURE() << scene << " starts overlapping";
    return 0;
  }
  FrameLoop sim(w);
  std::vector<int> frames_in_contact(w.bodies.size(), 0);
  int capped_in_a_row = 0;
  std::vector<char> touched(w.bodies.size());
  for (int f = 1; f <= frames; ++f) {
    const FrameStats stats = sim.step();
    for (const Body& b : w.bodies) {
      if (!(b.x.allFinite() && b.q.coeffs().allFinite())) {
        ADD_FAILURE() << scene << " frame " << f << ": " << b.name << " is not finite";
        return 0;
      }
    }
    for (const auto& o : collision::find_overlaps(w, 1e-6)) {
      ADD_FAILURE() << scene << " frame " << f << ": " << w.bodies[o.body_a].name << " and "
                    << w.bodies[o.body_b].name << " overlap by " << o.depth;
    }
    const bool capped = stats.position_iterations >= w.settings.solver.max_position_iterations;
    capped_in_a_row = capped ? capped_in_a_row + 1 : 0;
    if (fail_on_recovery && (stats.warnings > (capped ? 1 : 0) || capped_in_a_row >= 3)) {
      ADD_FAILURE() << scene << " frame " << f << ": " << stats.warnings << " recoveries ("
                    << sim.last_momentum().warnings << " in the momentum update), "
                    << stats.position_iterations << " position QPs, " << stats.rollbacks << " rollbacks, "
                    << stats.close_pairs << " close pairs";
      return 0;
    }
    std::fill(touched.begin(), touched.end(), 0);
    for (const collision::Contact& c : sim.contacts()) {
      touched[static_cast<size_t>(c.body_a)] = 1;
      touched[static_cast<size_t>(c.body_b)] = 1;
    }
    for (size_t i = 0; i < w.bodies.size(); ++i) frames_in_contact[i] += touched[i];
  }
  int fewest = frames;
  for (size_t i = 0; i < w.bodies.size(); ++i) {
    if (w.bodies[i].is_dynamic()) fewest = std::min(fewest, frames_in_contact[i]);
  }
  return fewest;
}

inline void run_piles(int scenes, int min_bodies, int max_bodies, int frames, bool fail_on_recovery) {
  for (int seed = 0; seed < scenes; ++seed) {
    run_pile(seed, pile_size(seed, scenes, min_bodies, max_bodies), frames, fail_on_recovery);
  }
}

}  // namespace oba::test
