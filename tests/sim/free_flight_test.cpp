#include "oba/sim/free_flight.h"

#include <gtest/gtest.h>

#include "oba/sim/frame_loop.h"
#include "test_world.h"

namespace oba {
namespace {

TEST(FreeFlight, ThrownBodyFollowsTheParabola) {
  World w = test::empty_world();
  const int i = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(1, 2, 3));
  const Vec3 v0(4, -1, 12);
  w.bodies[i].p = w.bodies[i].mass * v0;
  FrameLoop sim(w);
  for (int f = 1; f <= 90; ++f) {
    sim.step();
    const double t = f * w.settings.frame_time;
    const Vec3 expected = Vec3(1, 2, 3) + v0 * t + 0.5 * t * t * w.settings.gravity;
    ASSERT_LE((w.bodies[i].x - expected).norm(), 1e-12 * (1.0 + expected.norm())) << "frame " << f;
    ASSERT_LE((w.bodies[i].velocity() - (v0 + t * w.settings.gravity)).norm(), 1e-12 * 20.0);
  }
}

// A 1 x 2 x 3 box spinning mostly about its intermediate axis: the classic
// unstable case, which flips over and over (the tennis-racket effect).
World tumbling_world() {
  World w = test::empty_world(Vec3::Zero());
  const int i = test::add_box(w, Vec3(0.5, 1.0, 1.5), Vec3::Zero());
  Body& b = w.bodies[i];
  const Vec3 omega(0.02, 3.0, 0.03);
  b.l = b.inertia_world() * omega;
  return w;
}

TEST(FreeFlight, AsymmetricBodyConservesMomentumAndEnergyOver1000Frames) {
  World w = tumbling_world();
  Body& b = w.bodies[0];
  const Vec3 l0 = b.l;
  const double e0 = b.kinetic_energy();
  FrameLoop sim(w);
  double min_spin = 3.0;  // the intermediate-axis component of ω in body coordinates
  for (int f = 0; f < 1000; ++f) {
    sim.step();
    ASSERT_LE((b.l - l0).norm(), 1e-9 * l0.norm());
    ASSERT_NEAR(b.kinetic_energy(), e0, 1e-9 * e0) << "frame " << f;
    min_spin = std::min(min_spin, (b.inv_inertia * (b.q.conjugate() * b.l)).y());
  }
  // It tumbles: seen from the body, the spin about the intermediate axis
  // reverses at every flip; a body spinning at constant ω would keep +3 rad/s.
  EXPECT_LT(min_spin, -2.5);
}

TEST(FreeFlight, TumblingMatchesAFineReferenceIntegration) {
  // Orientation after 2 s against the same ODE integrated with 100x smaller
  // steps (by splitting each frame into 100 sub-frames).
  World coarse = tumbling_world();
  Body& b = coarse.bodies[0];
  Quat q_fine = b.q;
  const double dt = coarse.settings.frame_time;
  for (int f = 0; f < 60; ++f) {
    for (int s = 0; s < 100; ++s) q_fine = torque_free_orientation(q_fine, b.l, b.inv_inertia, dt / 100);
  }
  FrameLoop sim(coarse);
  for (int f = 0; f < 60; ++f) sim.step();
  EXPECT_LE((b.q.toRotationMatrix() - q_fine.toRotationMatrix()).norm(), 1e-7);
}

TEST(FreeFlight, CubeSpinsAtConstantRate) {
  World w = test::empty_world(Vec3::Zero());
  const int i = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3::Zero());
  Body& b = w.bodies[i];
  const Vec3 omega(0, 0, 2.0);
  b.l = b.inertia_world() * omega;
  FrameLoop sim(w);
  for (int f = 0; f < 30; ++f) sim.step();
  const Quat expected(Eigen::AngleAxisd(2.0, Vec3::UnitZ()));  // 2 rad/s for 1 s
  EXPECT_LE((b.q.toRotationMatrix() - expected.toRotationMatrix()).norm(), 1e-12);
}

}  // namespace
}  // namespace oba
