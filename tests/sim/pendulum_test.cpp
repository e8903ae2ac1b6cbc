// The paper's pendulum of six linked sticks (Fig. 7) swinging for 1000
// frames (under a second): its joints stay together and its total energy
// never rises (the frame's energy guard, docs/contact-response.md), yet it
// keeps swinging.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "oba/sim/frame_loop.h"
#include "test_world.h"

namespace oba {
namespace {

// Six sticks 0.5 m long laid out horizontally from the pivot, released at rest.
World six_stick_pendulum() {
  World w = test::empty_world();
  int previous = -1;
  for (int i = 0; i < 6; ++i) {
    const int s = test::add_box(w, Vec3(0.25, 0.03, 0.03), Vec3(0.25 + 0.5 * i, 0, 0));
    Joint j;
    j.body_a = s;
    j.anchor_a = Vec3(-0.25, 0, 0);
    j.body_b = previous;
    j.anchor_b = previous < 0 ? Vec3::Zero() : Vec3(0.25, 0, 0);
    w.joints.push_back(j);
    previous = s;
  }
  return w;
}

TEST(Pendulum, SixSticksSwingWithoutStretchingOrGainingEnergy) {
  World w = six_stick_pendulum();
  FrameLoop sim(w);
  double energy = w.kinetic_energy() + w.potential_energy();
  double first_swing = 0.0, last_swings = 0.0;
  for (int f = 1; f <= 1000; ++f) {
    sim.step();
    for (const Joint& j : w.joints) ASSERT_LT(w.joint_gap(j).norm(), 1e-6) << "frame " << f;
    const double now = w.kinetic_energy() + w.potential_energy();
    EXPECT_LE(now, energy + 1e-9 * (w.kinetic_energy() + std::abs(w.potential_energy()))) << "frame " << f;
    energy = now;
    double& peak = f <= 30 ? first_swing : last_swings;
    if (f <= 30 || f > 900) peak = std::max(peak, w.kinetic_energy());
  }
  // The guard takes what the projection adds, not the swing: the chain
  // still swings with a good part of the kinetic energy of its first fall.
  EXPECT_GT(last_swings, 0.2 * first_swing);
  std::printf("kinetic energy peaks: first swing %g J, last 100 frames %g J\n", first_swing, last_swings);
}

TEST(Pendulum, TheJointCorrectionsAccelerationQpCountsInTheFrameStatistics) {
  // Each frame solves two acceleration QPs: the joint correction's at the
  // new positions (FrameLoop::correct_jointed_velocities) and the stage's.
  // The frame's QP count holds both, as the QP log does.
  World w = six_stick_pendulum();
  FrameLoop sim(w);
  QpLog log;
  sim.set_qp_log(&log);
  for (int f = 1; f <= 5; ++f) {
    const size_t first = log.records.size();
    const FrameStats stats = sim.step();
    int acceleration = 0;
    for (size_t k = first; k < log.records.size(); ++k)
      acceleration += log.records[k].stage == QpStage::kAcceleration ? 1 : 0;
    EXPECT_GE(acceleration, 2) << "frame " << f;
    EXPECT_EQ(stats.qps, static_cast<int>(log.records.size() - first)) << "frame " << f;
  }
}

}  // namespace
}  // namespace oba
