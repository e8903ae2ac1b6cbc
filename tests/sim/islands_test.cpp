// Islands, sleeping and threads (docs/frame-loop.md): piles far apart are
// solved as if alone, a body thrown between piles joins them without
// overlap, a stack at rest sleeps frozen until a falling cube wakes it, and
// the thread count changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "oba/collision/close_pairs.h"
#include "oba/scene/scene_loader.h"
#include "oba/sim/islands.h"
#include "oba/sim/frame_loop.h"
#include "test_world.h"
#include "thread_determinism.h"

namespace oba {
namespace {

World floor_world() {
  World w = test::empty_world();
  const int i = test::add_box(w, Vec3(20, 20, 0.5), Vec3(0, 0, -0.5));
  w.bodies[static_cast<size_t>(i)].kind = BodyKind::kStatic;
  w.bodies[static_cast<size_t>(i)].name = "floor";
  w.assign_mass(w.bodies[static_cast<size_t>(i)]);
  return w;
}

// Three boxes stacked a little askew at (x, y), the top one dropped from higher up.
void add_pile(World& w, double x, double y) {
  for (int k = 0; k < 3; ++k) {
    const Quat q(Eigen::AngleAxisd(0.04 * (k - 1), Vec3(1, 2, 3).normalized()));
    test::add_box(w, Vec3(0.3, 0.25, 0.2), Vec3(x + 0.03 * k, y - 0.02 * k, 0.25 + 0.45 * k + 0.2 * (k == 2)), q);
  }
}

// The no-overlap guarantee after a frame, across islands too (exact narrow phase).
void expect_no_overlap(const World& w, int frame) {
  for (const collision::Overlap& o : collision::find_overlaps(w, 1e-9)) {
    const double diameter = std::min(w.shape_of(w.bodies[static_cast<size_t>(o.body_a)]).diameter(),
                                     w.shape_of(w.bodies[static_cast<size_t>(o.body_b)]).diameter());
    if (o.depth <= w.settings.solver.overlap_tolerance * diameter) continue;
    ADD_FAILURE() << "frame " << frame << ": " << w.bodies[static_cast<size_t>(o.body_a)].name << " and "
                  << w.bodies[static_cast<size_t>(o.body_b)].name << " overlap by " << o.depth;
  }
}

// A box of 0.1 × 2 × 1.2 m on `keys`, linearly interpolated: a paddle.
void add_paddle(World& w, std::vector<Keyframe> keys) {
  const int paddle = test::add_box(w, Vec3(0.05, 1.0, 0.6), keys.front().pose.position);
  Body& b = w.bodies[static_cast<size_t>(paddle)];
  b.kind = BodyKind::kAnimated;
  b.path = static_cast<int>(w.paths.size());
  w.assign_mass(b);
  w.paths.emplace_back(std::move(keys), Interpolation::kLinear);
}

TEST(BodyGroups, IslandsFollowTheBodiesNotTheLinkOrder) {
  World w = floor_world();
  for (int k = 0; k < 5; ++k) test::add_box(w, Vec3(0.1, 0.1, 0.1), Vec3(k, 0, 1));
  BodyGroups groups;
  groups.reset(w.bodies.size());
  groups.link(5, 2);
  groups.link(4, 1);
  std::vector<char> member(w.bodies.size(), 1);
  member[0] = 0;  // the floor
  std::vector<Island> islands;
  IslandScratch scratch;
  collect_islands(w, groups, member, islands, scratch);
  ASSERT_EQ(islands.size(), 3u);
  EXPECT_EQ(islands[0].bodies, (std::vector<int>{1, 4}));
  EXPECT_EQ(islands[1].bodies, (std::vector<int>{2, 5}));
  EXPECT_EQ(islands[2].bodies, (std::vector<int>{3}));

  // Fewer islands, then more again: the islands set aside and taken back
  // hold only their new bodies.
  groups.link(3, 1);
  groups.link(2, 1);
  collect_islands(w, groups, member, islands, scratch);
  ASSERT_EQ(islands.size(), 1u);
  EXPECT_EQ(islands[0].bodies, (std::vector<int>{1, 2, 3, 4, 5}));
  groups.reset(w.bodies.size());
  collect_islands(w, groups, member, islands, scratch);
  ASSERT_EQ(islands.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(islands[static_cast<size_t>(k)].bodies, (std::vector<int>{k + 1}));
}

TEST(Islands, TwoPilesFarApartMoveBitForBitAsEachAlone) {
  World a = floor_world(), b = floor_world(), both = floor_world();
  add_pile(a, -5, 0);
  add_pile(b, 5, 1);
  add_pile(both, -5, 0);
  add_pile(both, 5, 1);
  for (World* w : {&a, &b, &both}) w->settings.solver.sleep.enabled = false;
  FrameLoop sa(a), sb(b), sboth(both);
  for (int f = 1; f <= 45; ++f) {
    sa.step();
    sb.step();
    const FrameStats s = sboth.step();
    if (f == 45) {
      EXPECT_EQ(s.islands, 2);
    }
    for (size_t i = 1; i <= 3; ++i) {
      ASSERT_TRUE(test::same_state(a.bodies[i], both.bodies[i])) << "pile A body " << i << " at frame " << f;
      ASSERT_TRUE(test::same_state(b.bodies[i], both.bodies[i + 3])) << "pile B body " << i << " at frame " << f;
    }
  }
}

TEST(Islands, ABodyThrownFromOnePileIntoAnotherJoinsItWithoutOverlap) {
  World w = floor_world();
  add_pile(w, -1.2, 0);
  add_pile(w, 1.2, 0);
  w.settings.solver.sleep.enabled = false;
  const int thrown = test::add_box(w, Vec3(0.2, 0.2, 0.2), Vec3(-1.2, 0, 1.9));
  Body& t = w.bodies[static_cast<size_t>(thrown)];
  t.p = t.mass * Vec3(4.0, 0, 2.5);
  FrameLoop sim(w);
  // Once the piles have landed (frame 8): the piles and the cube in flight
  // are three islands; it hits the second pile, and they are one.
  int in_flight = 0, joined = 0;
  for (int f = 1; f <= 40; ++f) {
    const FrameStats s = sim.step();
    expect_no_overlap(w, f);
    if (f < 8) continue;
    if (s.islands == 3 && joined == 0) ++in_flight;
    if (s.islands == 2 && in_flight > 0) ++joined;
  }
  EXPECT_GT(in_flight, 0);
  EXPECT_GT(joined, 0);
  EXPECT_GT(w.bodies[static_cast<size_t>(thrown)].x.x(), 0.5);
}

// Without the look-ahead, islands link only by their gaps at the frame's
// start: a cube sliding fast into a pile learns of it only when the
// positions say so, and the two islands are merged and solved again.
TEST(Islands, IslandsThatMeetDuringThePositionLoopAreMergedWithoutOverlap) {
  World w = floor_world();
  w.settings.solver.look_ahead = false;
  w.settings.solver.sleep.enabled = false;
  add_pile(w, 1.0, 0);
  const int slider = test::add_box(w, Vec3(0.2, 0.2, 0.2), Vec3(-1.0, 0.05, 0.2));
  w.bodies[static_cast<size_t>(slider)].p = w.bodies[static_cast<size_t>(slider)].mass * Vec3(6.0, 0, 0);
  FrameLoop sim(w);
  bool joined = false;
  for (int f = 1; f <= 30; ++f) {
    const FrameStats s = sim.step();
    expect_no_overlap(w, f);
    if (f > 8 && s.islands == 1) joined = true;
  }
  EXPECT_TRUE(joined);
  // It stopped at the pile (pushing it, perhaps), not in it or through it.
  EXPECT_LT(w.bodies[static_cast<size_t>(slider)].x.x(), w.bodies[1].x.x() - 0.3 - 0.2 + 1e-3);
}

TEST(Sleeping, ASettledStackSleepsFrozenAndCostsNoQp) {
  World w = floor_world();
  add_pile(w, 0, 0);
  FrameLoop sim(w);
  int asleep_at = 0;
  for (int f = 1; f <= 200 && asleep_at == 0; ++f) {
    const FrameStats s = sim.step();
    expect_no_overlap(w, f);
    if (s.awake_bodies == 0) asleep_at = f;
  }
  ASSERT_GT(asleep_at, 0) << "the stack never slept";
  const std::vector<Body> frozen = w.bodies;
  for (int f = 0; f < 20; ++f) {
    const FrameStats s = sim.step();
    EXPECT_EQ(s.qps, 0);
    EXPECT_EQ(s.islands, 0);
    EXPECT_EQ(s.awake_bodies, 0);
    EXPECT_GT(s.contacts, 0);  // its contacts are still reported
  }
  for (size_t i = 1; i < w.bodies.size(); ++i) {
    EXPECT_TRUE(test::same_state(frozen[i], w.bodies[i])) << w.bodies[i].name;
    EXPECT_EQ(w.bodies[i].velocity(), Vec3::Zero());
    EXPECT_TRUE(sim.asleep(static_cast<int>(i)));
  }
}

TEST(Sleeping, ADroppedCubeWakesTheSleepingStackWithoutOverlap) {
  World w = floor_world();
  add_pile(w, 0, 0);
  w.settings.solver.sleep.frames = 10;
  const int cube = test::add_box(w, Vec3(0.15, 0.15, 0.15), Vec3(0.1, 0.05, 16));
  FrameLoop sim(w);
  bool stack_slept = false, woken = false;
  for (int f = 1; f <= 150; ++f) {
    const FrameStats s = sim.step();
    expect_no_overlap(w, f);
    if (s.awake_bodies == 1 && !sim.asleep(cube)) stack_slept = true;
    if (stack_slept && s.awake_bodies == 4) woken = true;
  }
  EXPECT_TRUE(stack_slept);
  EXPECT_TRUE(woken);
  EXPECT_GT(w.bodies[static_cast<size_t>(cube)].x.z(), 1.0);  // on the stack, not through it
}

TEST(Sleeping, ABlastWakesTheSleepingStack) {
  World w = floor_world();
  add_pile(w, 0, 0);
  w.settings.solver.sleep.frames = 10;
  // Once frame 120 is done (the stack sleeps from about frame 60 on).
  w.events.push_back(BlastEvent{120, Vec3(0.8, 0, 0.3), 1.5, 300.0});
  FrameLoop sim(w);
  Vec3 slept_at = Vec3::Zero();
  for (int f = 1; f <= 130; ++f) {
    const FrameStats s = sim.step();
    expect_no_overlap(w, f);
    if (f == 120) {
      EXPECT_EQ(s.awake_bodies, 0);
      slept_at = w.bodies[1].x;
    }
    if (f == 121) {
      EXPECT_EQ(s.awake_bodies, 3);
    }
  }
  EXPECT_GT((w.bodies[1].x - slept_at).norm(), 0.01);  // pushed away from the blast
}

TEST(Sleeping, AnAnimatedPaddleWakesTheSleepingStackAndPushesItWithoutOverlap) {
  World w = floor_world();
  add_pile(w, 0, 0);
  w.settings.solver.sleep.frames = 10;
  // Still until 4 s (frame 120), then 2.5 m/s through the stack.
  add_paddle(w, {{0.0, Pose{Vec3(-3.0, 0, 0.6), Quat::Identity()}},
                 {4.0, Pose{Vec3(-3.0, 0, 0.6), Quat::Identity()}},
                 {6.0, Pose{Vec3(2.0, 0, 0.6), Quat::Identity()}}});
  FrameLoop sim(w);
  bool slept = false, woken = false;
  for (int f = 1; f <= 170; ++f) {
    const FrameStats s = sim.step();
    expect_no_overlap(w, f);
    if (f > 100 && f < 140 && s.awake_bodies == 0) slept = true;
    if (slept && s.awake_bodies == 3) woken = true;
  }
  EXPECT_TRUE(slept);
  EXPECT_TRUE(woken);
  for (size_t i = 1; i <= 3; ++i) EXPECT_GT(w.bodies[i].x.x(), 0.3) << w.bodies[i].name;  // pushed along
}

// A path's velocity is zero from its last key on: the paddle that reaches
// its last key, inside the sleeping stack's room, within one frame still
// moved during that frame and must wake the stack, which it pushes aside.
TEST(Sleeping, APaddleThatStopsInsideTheSleepingStackStillWakesIt) {
  World w = floor_world();
  add_pile(w, 0, 0);
  w.settings.solver.sleep.frames = 10;
  // Still until 4 s (frame 120), then 0.6 m a frame, its last key at 4.15 s
  // 3 cm into the lowest box (whose face is at x = -0.3).
  add_paddle(w, {{0.0, Pose{Vec3(-3.0, 0, 0.6), Quat::Identity()}},
                 {4.0, Pose{Vec3(-3.0, 0, 0.6), Quat::Identity()}},
                 {4.15, Pose{Vec3(-0.32, 0, 0.6), Quat::Identity()}}});
  FrameLoop sim(w);
  bool slept = false;
  for (int f = 1; f <= 140; ++f) {
    const FrameStats s = sim.step();
    expect_no_overlap(w, f);
    if (f > 100 && f <= 120 && s.awake_bodies == 0) slept = true;
  }
  EXPECT_TRUE(slept);
  EXPECT_GT(w.bodies[1].x.x(), 0.0);  // the lowest box, pushed aside
}

TEST(Sleeping, SwitchedOffTheStackStillComesToRest) {
  World w = floor_world();
  add_pile(w, 0, 0);
  w.settings.solver.sleep.enabled = false;
  FrameLoop sim(w);
  for (int f = 1; f <= 150; ++f) {
    const FrameStats s = sim.step();
    EXPECT_EQ(s.awake_bodies, 3);
    expect_no_overlap(w, f);
  }
  for (size_t i = 1; i < w.bodies.size(); ++i) {
    EXPECT_LT(w.bodies[i].velocity().norm(), 1e-3) << w.bodies[i].name;
    EXPECT_LT(w.bodies[i].angular_velocity().norm(), 1e-2) << w.bodies[i].name;
  }
}

TEST(Threads, ManyPilesAreBitIdenticalOnOneTwoAndFourThreads) { test::expect_same_on_1_2_4_threads("many-piles", 4); }

}  // namespace
}  // namespace oba
