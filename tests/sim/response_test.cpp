// The momentum and acceleration QPs on contacts placed by hand: a unit cube
// on a static floor or incline, touching it at the four corners of its face.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "oba/sim/acceleration_update.h"
#include "oba/sim/momentum_update.h"
#include "test_world.h"

namespace oba {
namespace {

// A static slab (body 0) and a unit cube (body 1) resting on it, the slab's
// top face tilted by `incline` radians about y; contacts at the cube's four
// lower corners with n along the slab normal, from slab (A) to cube (B).
struct CubeOnSlab {
  World world;
  std::vector<collision::Contact> contacts;
  Vec3 normal, downhill;
};

CubeOnSlab cube_on_slab(double incline, double friction = 0.3) {
  CubeOnSlab s;
  s.world = test::empty_world();
  s.world.materials[0].friction = friction;
  const Quat tilt(Eigen::AngleAxisd(incline, Vec3::UnitY()));
  s.normal = tilt * Vec3::UnitZ();
  s.downhill = tilt * Vec3::UnitX();  // +x tilts down for a positive angle about y
  if (s.downhill.z() > 0) s.downhill = -s.downhill;
  const int slab = test::add_box(s.world, Vec3(5, 5, 0.5), tilt * Vec3(0, 0, -0.5), tilt);
  s.world.bodies[slab].kind = BodyKind::kStatic;
  s.world.assign_mass(s.world.bodies[slab]);
  const int cube = test::add_box(s.world, Vec3(0.5, 0.5, 0.5), tilt * Vec3(0, 0, 0.5), tilt);
  for (double x : {-0.5, 0.5}) {
    for (double y : {-0.5, 0.5}) {
      collision::Contact c;
      c.body_a = slab;
      c.body_b = cube;
      c.point = tilt * Vec3(x, y, 0);
      c.n = s.normal;
      c.nx = tilt * Vec3::UnitX();
      c.ny = c.n.cross(c.nx);
      s.contacts.push_back(c);
    }
  }
  return s;
}

TEST(MomentumUpdate, FlatLandingBouncesWithRestitution) {
  CubeOnSlab s = cube_on_slab(0.0);
  Body& cube = s.world.bodies[1];
  cube.p = cube.mass * Vec3(0, 0, -2.0);
  MomentumUpdate update(qp::Backend::Oba);
  const MomentumUpdateStats stats = update.apply(s.world, s.contacts);
  EXPECT_EQ(stats.collisions, 4);
  EXPECT_NEAR(cube.velocity().z(), 0.3 * 2.0, 1e-6);
  EXPECT_NEAR(cube.velocity().x(), 0.0, 1e-7);
  EXPECT_LT(cube.angular_velocity().norm(), 1e-6);
  EXPECT_LT(stats.kinetic_after, stats.kinetic_before);
}

TEST(MomentumUpdate, ObliqueLandingLosesTangentialSpeedWithinTheCone) {
  CubeOnSlab s = cube_on_slab(0.0);
  Body& cube = s.world.bodies[1];
  cube.p = cube.mass * Vec3(3.0, 0, -2.0);
  MomentumUpdate update(qp::Backend::Oba);
  update.apply(s.world, s.contacts);
  // The normal impulse is at least m·(1+ε)·2; friction takes away at most
  // μ (its upper, circumscribing value) of it from the tangential speed.
  EXPECT_GE(cube.velocity().z(), 0.6 - 1e-6);
  EXPECT_GE(cube.velocity().x(), 3.0 - 0.3 * (1.3 * 2.0 + cube.velocity().z() - 0.6) - 1e-6);
  EXPECT_LT(cube.velocity().x(), 3.0);
  for (const Vec3& j : update.impulses()) {
    const double jn = j.dot(Vec3::UnitZ());
    EXPECT_GE(jn, -1e-9);
    EXPECT_LE(std::hypot(j.x(), j.y()), 0.3 * jn + 1e-6);
  }
}

TEST(MomentumUpdate, KineticEnergyNeverRises) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  MomentumUpdate update(qp::Backend::Oba);
  for (int trial = 0; trial < 50; ++trial) {
    CubeOnSlab s = cube_on_slab(0.3 * u(rng) / 3.0);
    Body& cube = s.world.bodies[1];
    cube.p = cube.mass * Vec3(u(rng), u(rng), u(rng));
    cube.l = cube.inertia_world() * Vec3(u(rng), u(rng), u(rng));
    const MomentumUpdateStats stats = update.apply(s.world, s.contacts);
    EXPECT_LE(stats.kinetic_after, stats.kinetic_before * (1.0 + 1e-9) + 1e-9)
        << "trial " << trial << " qps " << stats.qps << " limited " << stats.energy_limited << " warnings " << stats.warnings;
  }
}

TEST(AccelerationUpdate, CubeAtRestOnFloorFeelsNoAcceleration) {
  for (double mu : {0.0, 0.3}) {
    CubeOnSlab s = cube_on_slab(0.0, mu);
    AccelerationUpdate update(qp::Backend::Oba);
    update.apply(s.world, s.contacts);
    EXPECT_LT(s.world.bodies[1].a.norm(), 1e-7) << "mu " << mu;
    EXPECT_LT(s.world.bodies[1].alpha.norm(), 1e-7) << "mu " << mu;
  }
}

TEST(AccelerationUpdate, FrictionHoldsTheCubeOnAGentleIncline) {
  CubeOnSlab s = cube_on_slab(10.0 * std::numbers::pi / 180.0);
  AccelerationUpdate update(qp::Backend::Oba);
  update.apply(s.world, s.contacts);
  EXPECT_LT(s.world.bodies[1].a.norm(), 1e-6);
}

TEST(AccelerationUpdate, CubeSlidesDownASteepInclineAtCoulombRate) {
  const double theta = 30.0 * std::numbers::pi / 180.0, mu = 0.3, g = 10.0;
  CubeOnSlab s = cube_on_slab(theta, mu);
  AccelerationUpdate update(qp::Backend::Oba);
  update.apply(s.world, s.contacts);
  const Vec3 a = s.world.bodies[1].a;
  const double along = a.dot(s.downhill);
  // The octagon lies between the inscribed and circumscribed cones.
  EXPECT_GE(along, g * (std::sin(theta) - mu * std::cos(theta)) - 0.05);
  EXPECT_LE(along, g * (std::sin(theta) - mu * kCosPiOver8 * std::cos(theta)) + 0.05);
  EXPECT_LT(std::abs(a.dot(s.normal)), 0.1);
}

// A cube sliding and spinning down a steep incline of high friction: its
// four corners slide in different directions, coupled through the cube, and
// the tip moves shrink slowly (μ²/(1 + μ²) ≈ 0.59 per solve for μ = 1.2).
// The iteration stops when no tip moves by overlap tolerance × diameter /
// Δt² (acceleration_update.cpp); its answer moves the cube within a few
// overlap tolerances, over one frame, of where the iteration run to the
// tight/slack tolerance (overlap tolerance 0) moves it, in fewer solves
// (29 against 40).
TEST(AccelerationUpdate, ConeIterationStopsWithinAFramesToleranceOfItsFixedPoint) {
  const double theta = 55.0 * std::numbers::pi / 180.0, mu = 1.2;
  struct Answer {
    Vec3 a, alpha, normal;
    AccelerationUpdateStats stats;
  };
  const double tolerance = test::empty_world().settings.solver.overlap_tolerance;
  auto solve = [&](double overlap_tolerance) {
    CubeOnSlab s = cube_on_slab(theta, mu);
    s.world.settings.solver.overlap_tolerance = overlap_tolerance;
    s.world.settings.solver.acceleration_iterations = 1000;
    Body& cube = s.world.bodies[1];
    cube.p = cube.mass * (0.3 * s.downhill + 0.2 * s.normal.cross(s.downhill));
    cube.l = cube.inertia_world() * (1.5 * s.normal);
    AccelerationUpdate update(qp::Backend::Oba);
    const AccelerationUpdateStats stats = update.apply(s.world, s.contacts);
    return Answer{cube.a, cube.alpha, s.normal, stats};
  };
  // The reference runs until no tip moves beyond what the tight/slack test
  // resolves (overlap tolerance 0).
  const Answer fixed_point = solve(0.0);
  const Answer answer = solve(tolerance);
  EXPECT_GE(fixed_point.stats.qps, 4);
  EXPECT_LT(answer.stats.qps, fixed_point.stats.qps);
  const double dt = test::empty_world().settings.frame_time, diameter = std::sqrt(3.0);
  // The moves still to come sum to at most 2.3 times the last (ρ ≤ 0.7).
  const double allowed = 3.0 * tolerance * diameter;
  EXPECT_LE((answer.a - fixed_point.a).norm() * dt * dt, allowed);
  EXPECT_LE((answer.alpha - fixed_point.alpha).norm() * 0.5 * diameter * dt * dt, allowed);
  // Still sliding, not lifted off the incline.
  EXPECT_LT(std::abs(answer.a.dot(answer.normal)), 0.1);
  EXPECT_GT(answer.a.norm(), 0.1);
}

TEST(AccelerationUpdate, FrictionlessInclineGivesGSinTheta) {
  const double theta = 0.4;
  CubeOnSlab s = cube_on_slab(theta, 0.0);
  AccelerationUpdate update(qp::Backend::Oba);
  update.apply(s.world, s.contacts);
  const Vec3 a = s.world.bodies[1].a;
  EXPECT_NEAR(a.dot(s.downhill), 10.0 * std::sin(theta), 1e-6);
  EXPECT_NEAR(a.dot(s.normal), 0.0, 1e-6);
  EXPECT_LT(s.world.bodies[1].alpha.norm(), 1e-6);
}

TEST(AccelerationUpdate, UntouchedBodiesFallFreely) {
  World w = test::empty_world();
  test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 5));
  w.bodies[0].a = Vec3(1, 2, 3);
  AccelerationUpdate update(qp::Backend::Oba);
  update.apply(w, {});
  EXPECT_EQ(w.bodies[0].a, w.settings.gravity);
}

// A stick hanging from the world by a joint at its top end, swinging.
TEST(Joints, AttachmentImpulseAndAccelerationKeepTheCommonPoint) {
  World w = test::empty_world();
  const int stick = test::add_box(w, Vec3(0.05, 0.05, 0.5), Vec3(0, 0, -0.5));
  Body& b = w.bodies[stick];
  w.joints.push_back(Joint{stick, -1, Vec3(0, 0, 0.5), Vec3::Zero()});
  // Moving as it never could on its pivot: translating and spinning.
  b.p = b.mass * Vec3(1.0, 0.5, 0.2);
  b.l = b.inertia_world() * Vec3(0.0, 2.0, 0.3);
  MomentumUpdate momentum(qp::Backend::Oba);
  momentum.apply(w, {});
  const Vec3 pivot_velocity = b.velocity() + b.angular_velocity().cross(Vec3::Zero() - b.x);
  EXPECT_LT(pivot_velocity.norm(), 1e-7);

  AccelerationUpdate acceleration(qp::Backend::Oba);
  acceleration.apply(w, {});
  const Vec3 r = Vec3::Zero() - b.x;
  const Vec3 omega = b.angular_velocity();
  const Vec3 gamma = -(b.inv_inertia_world() * omega.cross(b.inertia_world() * omega));
  const Vec3 pivot_accel = b.a + (b.alpha + gamma).cross(r) + omega.cross(omega.cross(r));
  EXPECT_LT(pivot_accel.norm(), 1e-6);
}

}  // namespace
}  // namespace oba
