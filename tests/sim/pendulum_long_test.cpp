// The paper's pendulum of six linked sticks (Fig. 7) swinging for 1000
// frames: its joints stay together (CTest label "long"). Its energy is not
// asserted: the position update's projection onto the joints is not
// energy-aware and the chain gains a few per cent of its kinetic energy
// (docs/position-update.md, an open problem).
#include <gtest/gtest.h>

#include "oba/sim/simulation.h"
#include "test_world.h"

namespace oba {
namespace {

TEST(PendulumLong, SixSticksSwingWithoutStretching) {
  World w = test::empty_world();
  int previous = -1;
  for (int i = 0; i < 6; ++i) {
    // Sticks 0.5 m long laid out horizontally from the pivot, released at rest.
    const int s = test::add_box(w, Vec3(0.25, 0.03, 0.03), Vec3(0.25 + 0.5 * i, 0, 0));
    Joint j;
    j.body_a = s;
    j.anchor_a = Vec3(-0.25, 0, 0);
    j.body_b = previous;
    j.anchor_b = previous < 0 ? Vec3::Zero() : Vec3(0.25, 0, 0);
    w.joints.push_back(j);
    previous = s;
  }
  Simulation sim(w);
  for (int f = 1; f <= 1000; ++f) {
    sim.step();
    for (const Joint& j : w.joints) ASSERT_LT(w.joint_gap(j).norm(), 1e-6) << "frame " << f;
  }
}

}  // namespace
}  // namespace oba
