#include "oba/sim/frame_loop.h"

#include <gtest/gtest.h>

#include <cstring>

#include "test_world.h"

namespace oba {
namespace {

TEST(FrameLoop, FrameCounterAndTimeAdvanceWithoutDrift) {
  World w = test::empty_world();
  test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3::Zero());
  FrameLoop sim(w);
  FrameStats last;
  for (int f = 0; f < 300; ++f) last = sim.step();
  EXPECT_EQ(w.frame, 300);
  EXPECT_EQ(last.frame, 300);
  EXPECT_EQ(w.time, 300 * w.settings.frame_time);
}

TEST(FrameLoop, StaticBodiesNeverMove) {
  World w = test::empty_world();
  const int i = test::add_box(w, Vec3(2, 2, 0.1), Vec3(0, 0, -1));
  w.bodies[i].kind = BodyKind::kStatic;
  w.assign_mass(w.bodies[i]);
  FrameLoop sim(w);
  for (int f = 0; f < 10; ++f) sim.step();
  EXPECT_EQ(w.bodies[i].x, Vec3(0, 0, -1));
  EXPECT_EQ(w.bodies[i].q.coeffs(), Quat::Identity().coeffs());
}

TEST(FrameLoop, AnimatedBodiesFollowTheirPath) {
  World w = test::empty_world();
  const int i = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3::Zero());
  w.bodies[i].kind = BodyKind::kAnimated;
  w.bodies[i].path = 0;
  w.assign_mass(w.bodies[i]);
  w.paths.emplace_back(std::vector<Keyframe>{{0.0, Pose{Vec3(0, 0, 0), Quat::Identity()}},
                                             {1.0, Pose{Vec3(3, 0, 0), Quat::Identity()}}},
                       Interpolation::kLinear);
  FrameLoop sim(w);
  for (int f = 0; f < 15; ++f) sim.step();  // t = 0.5 s
  EXPECT_NEAR(w.bodies[i].x.x(), 1.5, 1e-12);
  EXPECT_NEAR(w.bodies[i].velocity().x(), 3.0, 1e-6);
}

TEST(AnimatedPath, VelocityAtTheFirstKeyIsTheFullRate) {
  const AnimatedPath path(std::vector<Keyframe>{{0.0, Pose{Vec3::Zero(), Quat::Identity()}},
                                                {2.0, Pose{Vec3(4, 0, 0), Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ()))}}},
                          Interpolation::kLinear);
  const PathSample s = path.sample(0.0);
  EXPECT_NEAR(s.velocity.x(), 2.0, 1e-6);
  EXPECT_NEAR(s.angular_velocity.z(), 0.5, 1e-6);
}

TEST(FrameLoop, BlastPushesBodiesInsideItsRadiusAway) {
  World w = test::empty_world(Vec3::Zero());
  const int near = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(1, 0, 0));
  const int far = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(10, 0, 0));
  w.events.push_back(BlastEvent{0, Vec3::Zero(), 4.0, 100.0});
  FrameLoop sim(w);
  sim.step();
  // Full impulse scaled by (1 - r/R) = 0.75, along +x.
  EXPECT_NEAR(w.bodies[near].p.x(), 75.0, 1e-12);
  EXPECT_EQ(w.bodies[far].p, Vec3::Zero());
}

TEST(FrameLoop, SameWorldGivesBitIdenticalResults) {
  auto run = [] {
    World w = test::empty_world();
    const int i = test::add_box(w, Vec3(0.5, 1.0, 1.5), Vec3::Zero());
    w.bodies[i].p = Vec3(1, 2, 3);
    w.bodies[i].l = Vec3(3, -1, 2);
    FrameLoop sim(w);
    for (int f = 0; f < 100; ++f) sim.step();
    return w.bodies[i];
  };
  const Body a = run(), b = run();
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(std::memcmp(a.q.coeffs().data(), b.q.coeffs().data(), sizeof(double) * 4), 0);
}

}  // namespace
}  // namespace oba
