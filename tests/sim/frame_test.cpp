// Whole frames: the position update, the impulses and the accelerations on
// small scenes with analytic answers, with the no-overlap invariant checked
// after every frame by the narrow phase's independent overlap test.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "oba/collision/close_pairs.h"
#include "oba/sim/frame_loop.h"
#include "test_world.h"

namespace oba {
namespace {

void expect_no_overlap(const World& w, int frame) {
  const auto overlaps = collision::find_overlaps(w, 1e-6);
  for (const auto& o : overlaps) {
    ADD_FAILURE() << "frame " << frame << ": bodies " << w.bodies[o.body_a].name << " and "
                  << w.bodies[o.body_b].name << " overlap by " << o.depth;
  }
}

void expect_finite(const World& w, int frame) {
  for (const Body& b : w.bodies) {
    ASSERT_TRUE(b.x.allFinite() && b.q.coeffs().allFinite() && b.p.allFinite() && b.l.allFinite())
        << "frame " << frame << ": " << b.name;
  }
}

// A static floor slab, its top face at z = 0 (tilted by `incline` about y).
int add_floor(World& w, double incline = 0.0) {
  const Quat tilt(Eigen::AngleAxisd(incline, Vec3::UnitY()));
  const int i = test::add_box(w, Vec3(20, 20, 0.5), tilt * Vec3(0, 0, -0.5), tilt);
  w.bodies[i].kind = BodyKind::kStatic;
  w.bodies[i].name = "floor";
  w.assign_mass(w.bodies[i]);
  return i;
}

TEST(Frame, CubeDroppedOnTheFloorComesToRestTouchingIt) {
  World w = test::empty_world();
  add_floor(w);
  const int cube = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 1.5));
  FrameLoop sim(w);
  for (int f = 1; f <= 120; ++f) {
    sim.step();
    expect_no_overlap(w, f);
    expect_finite(w, f);
  }
  const Body& b = w.bodies[cube];
  // Resting on z = 0: gap and overlap within the documented tolerance,
  // overlap_tolerance times the smaller diameter (docs/position-update.md).
  EXPECT_NEAR(b.x.z(), 0.5, w.settings.solver.overlap_tolerance * w.shape_of(b).diameter());
  EXPECT_LT(b.velocity().norm(), 1e-6);
  EXPECT_EQ(sim.contacts().size(), 4u);
}

TEST(Frame, FlatLandingReboundsWithRestitutionThenSettles) {
  World w = test::empty_world();
  add_floor(w);
  const int cube = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 2.0));
  FrameLoop sim(w);
  bool bounced = false;
  for (int f = 1; f <= 200; ++f) {
    const Body before = w.bodies[cube];
    const FrameStats s = sim.step();
    expect_no_overlap(w, f);
    if (!bounced && s.collisions > 0) {
      // v⁻ is the velocity at the end of the free flight of this frame.
      const double v_minus = before.velocity().z() + w.settings.frame_time * before.a.z();
      EXPECT_NEAR(w.bodies[cube].velocity().z(), -0.3 * v_minus, 1e-6) << "frame " << f;
      bounced = true;
    }
  }
  EXPECT_TRUE(bounced);
  EXPECT_LT(w.bodies[cube].velocity().norm(), 1e-6);
}

TEST(Frame, BoxOnGentleInclineStaysPut) {
  const double theta = 10.0 * std::numbers::pi / 180.0;
  World w = test::empty_world();
  add_floor(w, theta);
  const Quat tilt(Eigen::AngleAxisd(theta, Vec3::UnitY()));
  const int cube = test::add_box(w, Vec3(0.5, 0.5, 0.5), tilt * Vec3(0, 0, 0.5), tilt);
  FrameLoop sim(w);
  const Vec3 start = w.bodies[cube].x;
  for (int f = 1; f <= 300; ++f) {
    sim.step();
    expect_no_overlap(w, f);
  }
  EXPECT_LT((w.bodies[cube].x - start).norm(), 1e-6);
}

TEST(Frame, BoxSlidesDownSteepInclineAtCoulombRate) {
  const double theta = 30.0 * std::numbers::pi / 180.0, mu = 0.3, g = 10.0;
  World w = test::empty_world();
  add_floor(w, theta);
  const Quat tilt(Eigen::AngleAxisd(theta, Vec3::UnitY()));
  const int cube = test::add_box(w, Vec3(0.5, 0.5, 0.5), tilt * Vec3(0, 0, 0.5), tilt);
  const Vec3 downhill = tilt * Vec3::UnitX();
  FrameLoop sim(w);
  const Vec3 start = w.bodies[cube].x;
  const int frames = 30;
  for (int f = 1; f <= frames; ++f) {
    sim.step();
    expect_no_overlap(w, f);
  }
  // s = ½ a t² from rest.
  const double t = frames * w.settings.frame_time;
  const double a = 2.0 * (w.bodies[cube].x - start).dot(downhill) / (t * t);
  EXPECT_GE(a, g * (std::sin(theta) - mu * std::cos(theta)) * 0.98);
  EXPECT_LE(a, g * (std::sin(theta) - mu * std::cos(std::numbers::pi / 8) * std::cos(theta)) * 1.02);
}

TEST(Frame, MomentumStepNeverCreatesKineticEnergy) {
  World w = test::empty_world();
  add_floor(w);
  for (int i = 0; i < 4; ++i) {
    const Quat q(Eigen::AngleAxisd(0.3 * i + 0.2, Vec3(1, 2, 3).normalized()));
    const int b = test::add_box(w, Vec3(0.3, 0.4, 0.5), Vec3(0.2 * i, -0.1 * i, 1.0 + 1.3 * i), q);
    w.bodies[b].l = w.bodies[b].inertia_world() * Vec3(1.0 - i, 0.5 * i, 2.0);
  }
  FrameLoop sim(w);
  for (int f = 1; f <= 150; ++f) {
    sim.step();
    expect_no_overlap(w, f);
    expect_finite(w, f);
    EXPECT_LE(sim.last_momentum().kinetic_after, sim.last_momentum().kinetic_before * (1 + 1e-9) + 1e-9)
        << "frame " << f;
  }
}

}  // namespace
}  // namespace oba
