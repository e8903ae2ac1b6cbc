// Issue-level behaviour of whole runs: stacks come to rest and stay there,
// a tumbling body's energy only falls, frictionless spheres keep sliding,
// a chain of sticks swings without stretching or gaining energy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "oba/collision/close_pairs.h"
#include "oba/sim/simulation.h"
#include "test_world.h"

namespace oba {
namespace {

int add_static(World& w, const Vec3& half, const Vec3& x, const Quat& q = Quat::Identity()) {
  const int i = test::add_box(w, half, x, q);
  w.bodies[i].kind = BodyKind::kStatic;
  w.assign_mass(w.bodies[i]);
  return i;
}

// The position update's guarantee (docs/position-update.md): no pair
// overlaps by more than overlap_tolerance times the smaller diameter.
void expect_no_overlap(const World& w, int frame) {
  for (const auto& o : collision::find_overlaps(w, 1e-9)) {
    const double diameter = std::min(w.shape_of(w.bodies[static_cast<size_t>(o.body_a)]).diameter(),
                                     w.shape_of(w.bodies[static_cast<size_t>(o.body_b)]).diameter());
    if (o.depth <= w.settings.solver.overlap_tolerance * diameter) continue;
    ADD_FAILURE() << "frame " << frame << ": " << w.bodies[o.body_a].name << " and " << w.bodies[o.body_b].name
                  << " overlap by " << o.depth;
  }
}

// `cubes` unit cubes released one above another into a 1.2 m square shaft.
World shaft_stack(int cubes) {
  World w = test::empty_world();
  add_static(w, Vec3(2, 2, 0.5), Vec3(0, 0, -0.5));
  add_static(w, Vec3(0.25, 1.0, 8), Vec3(-0.85, 0, 8));
  add_static(w, Vec3(0.25, 1.0, 8), Vec3(0.85, 0, 8));
  add_static(w, Vec3(0.6, 0.25, 8), Vec3(0, -0.85, 8));
  add_static(w, Vec3(0.6, 0.25, 8), Vec3(0, 0.85, 8));
  for (int i = 0; i < cubes; ++i) {
    const Quat q(Eigen::AngleAxisd(0.05 * ((i % 3) - 1), Vec3(1, 2, 0).normalized()));
    test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.03 * ((i % 2) ? 1 : -1), 0.02 * ((i % 3) - 1), 0.6 + 1.3 * i), q);
  }
  return w;
}

void expect_stack_settles_and_rests(int cubes, int settle_frames, int rest_frames) {
  World w = shaft_stack(cubes);
  Simulation sim(w);
  for (int f = 1; f <= settle_frames; ++f) {
    sim.step();
    expect_no_overlap(w, f);
  }
  // Resting: no body moves more than 1e-6 m in any frame.
  std::vector<Vec3> last;
  for (const Body& b : w.bodies) last.push_back(b.x);
  for (int f = 1; f <= rest_frames; ++f) {
    sim.step();
    for (size_t i = 0; i < w.bodies.size(); ++i) {
      ASSERT_LT((w.bodies[i].x - last[i]).norm(), 1e-6) << w.bodies[i].name << " moved in rest frame " << f;
      last[i] = w.bodies[i].x;
    }
  }
  // Stacked: each cube on the one below.
  for (int i = 0; i < cubes; ++i) EXPECT_NEAR(w.bodies[5 + i].x.z(), 0.5 + i, 0.05);
}

TEST(Settling, ThreeCubeStackComesToRestAndStays) { expect_stack_settles_and_rests(3, 150, 60); }

TEST(Settling, TumblingBodyOnTheFloorOnlyLosesEnergy) {
  World w = test::empty_world();
  add_static(w, Vec3(10, 10, 0.5), Vec3(0, 0, -0.5));
  const int box = test::add_box(w, Vec3(0.3, 0.5, 0.2), Vec3(0, 0, 0.8),
                                Quat(Eigen::AngleAxisd(0.4, Vec3(1, 1, 0).normalized())));
  w.bodies[box].p = w.bodies[box].mass * Vec3(1.5, 0, 0);
  w.bodies[box].l = w.bodies[box].inertia_world() * Vec3(0, 4, 1);
  Simulation sim(w);
  double energy = w.kinetic_energy() + w.potential_energy();
  for (int f = 1; f <= 150; ++f) {
    sim.step();
    expect_no_overlap(w, f);
    const double now = w.kinetic_energy() + w.potential_energy();
    // Neither the impulses nor, through the energy guard, the position
    // update's projection out of the floor add energy
    // (docs/contact-response.md); rounding aside.
    EXPECT_LE(now, energy + 1e-9 * std::abs(energy)) << "frame " << f;
    energy = now;
  }
}

TEST(Settling, FrictionlessSphereInABowlKeepsSliding) {
  World w = test::empty_world();
  w.materials[0].friction = 0.0;
  w.materials[0].restitution = 0.0;
  // A V-shaped trough of two static slabs at ±20°.
  const double tilt = 20.0 * 3.14159265358979 / 180.0;
  for (double side : {-1.0, 1.0}) {
    const Quat q(Eigen::AngleAxisd(-side * tilt, Vec3::UnitY()));
    add_static(w, Vec3(3, 3, 0.25), q * Vec3(0, 0, -0.25) + Vec3(side * 2.8, 0, 0), q);
  }
  w.shapes.push_back(Shape::build({ConvexPart::make_sphere(Vec3::Zero(), 0.3)}).value());
  Body s;
  s.name = "sphere";
  s.shape = static_cast<int>(w.shapes.size()) - 1;
  s.material = 0;
  // On the right slab, resting on its surface, 1.5 m from the bottom line.
  const Quat q(Eigen::AngleAxisd(-tilt, Vec3::UnitY()));
  const Vec3 surface = Vec3(2.8, 0, 0) + q * Vec3(-1.5, 0, 0);
  s.x = surface + q * Vec3(0, 0, 0.3 + 1e-4);
  w.assign_mass(s);
  w.bodies.push_back(s);
  const int sphere = static_cast<int>(w.bodies.size()) - 1;
  Simulation sim(w);
  double max_speed = 0.0;
  int crossings = 0;
  double last_x = w.bodies[sphere].x.x();
  for (int f = 1; f <= 240; ++f) {
    sim.step();
    expect_no_overlap(w, f);
    max_speed = std::max(max_speed, w.bodies[sphere].velocity().norm());
    if ((last_x > 0) != (w.bodies[sphere].x.x() > 0)) ++crossings;
    last_x = w.bodies[sphere].x.x();
  }
  EXPECT_GT(crossings, 2);  // it slides back and forth through the bottom
  EXPECT_GT(w.bodies[sphere].velocity().norm() + std::abs(w.bodies[sphere].x.x()), 0.1);  // not at rest
  EXPECT_GT(max_speed, 1.0);
}

}  // namespace
}  // namespace oba
