// The paper's eight scenes of Table 2 (section 4) and the efficiency
// experiment's shaft: each loads with the body counts and constants the paper
// gives, and runs a few frames without two bodies overlapping after any frame.
// The full runs are `oba bench` and the "long" test below.
#include <gtest/gtest.h>

#include <string>

#include "oba/collision/close_pairs.h"
#include "oba/scene/scene_loader.h"
#include "oba/sim/frame_loop.h"

namespace oba {
namespace {

struct PaperScene {
  const char* file;
  int dynamic;   // Table 2's #solids (the robot's animated arm and claw included)
  int animated;
  int frames;    // Table 2's #frames
  double restitution;
  double friction;
  int quick_frames;  // for the default suite
};

// Table 2; the robot's 306 solids are 300 in the pool and 6 animated links.
constexpr PaperScene kScenes[] = {
    {"stack", 10, 0, 600, 0.3, 0.3, 4},       {"cubejam", 100, 0, 1500, 0.3, 0.3, 3},
    {"wall", 90, 0, 600, 0.3, 0.3, 3},        {"jacks", 50, 0, 1500, 0.3, 0.3, 4},
    {"pendulum", 6, 0, 1000, 0.3, 0.3, 10},   {"hybrid", 100, 0, 1500, 0.3, 0.3, 3},
    {"hourglass", 1000, 0, 2000, 0.7, 0.0, 2}, {"robot", 300, 6, 580, 0.3, 0.3, 2},
    {"efficiency", 200, 0, 300, 0.3, 0.3, 2}};

World load(const char* name) {
  const std::string path = std::string(OBA_SOURCE_DIR) + "/scenes/" + name + ".json";
  Result<World> w = load_scene_file(path);
  if (!w.ok()) ADD_FAILURE() << w.error();
  return w.ok() ? std::move(w).value() : World{};
}

std::string describe(const World& w, const collision::Overlap& o) {
  return w.bodies[static_cast<size_t>(o.body_a)].name + " and " + w.bodies[static_cast<size_t>(o.body_b)].name +
         " overlap by " + std::to_string(o.depth) + " m";
}

// Runs `frames` frames and checks the no-overlap invariant after each.
// Solver recoveries (FrameStats::warnings) are not asserted here: they are
// the QP layer's, and `oba bench` reports them per scene (docs/results.md).
void run_without_overlap(World& world, int frames) {
  FrameLoop sim(world);
  for (int f = 0; f < frames; ++f) {
    const FrameStats s = sim.step();
    for (const collision::Overlap& o : collision::find_overlaps(world, 1e-6))
      ADD_FAILURE() << "frame " << s.frame << ": " << describe(world, o);
    for (const Body& b : world.bodies) ASSERT_TRUE(b.x.allFinite()) << b.name << " at frame " << s.frame;
  }
}

class PaperScenes : public ::testing::TestWithParam<PaperScene> {};

TEST_P(PaperScenes, MatchTable2AndSection4Constants) {
  const PaperScene& p = GetParam();
  const World world = load(p.file);
  ASSERT_FALSE(world.bodies.empty());
  int dynamic = 0, animated = 0;
  for (const Body& b : world.bodies) {
    dynamic += b.is_dynamic() ? 1 : 0;
    animated += b.kind == BodyKind::kAnimated ? 1 : 0;
  }
  EXPECT_EQ(dynamic, p.dynamic);
  EXPECT_EQ(animated, p.animated);
  EXPECT_EQ(world.settings.frames, p.frames);
  EXPECT_DOUBLE_EQ(world.settings.gravity.norm(), 10.0);
  for (const Material& m : world.materials) {
    EXPECT_DOUBLE_EQ(m.density, 800.0) << m.name;
    EXPECT_DOUBLE_EQ(m.restitution, p.restitution) << m.name;
    EXPECT_DOUBLE_EQ(m.friction, p.friction) << m.name;
  }
  EXPECT_TRUE(collision::find_overlaps(world, 1e-6).empty());
}

TEST_P(PaperScenes, RunsAFewFramesWithoutOverlap) {
  World world = load(GetParam().file);
  ASSERT_FALSE(world.bodies.empty());
  run_without_overlap(world, GetParam().quick_frames);
}

INSTANTIATE_TEST_SUITE_P(Table2, PaperScenes, ::testing::ValuesIn(kScenes),
                         [](const ::testing::TestParamInfo<PaperScene>& p) { return std::string(p.param.file); });

// A runaway frame of the past: in Cubejam's frame 7 the position loop
// alternated between two iterates, each overlapping by 0.1 mm after the
// other's turn, until its cap of 50 QPs (1.25 s, 20× the scene's median
// frame). Each vertex row now keeps the margin of its body's last turn
// (position_qp.cpp), and no frame of the first ten reaches the cap.
TEST(PaperScenes, CubejamsFirstFramesConvergeBeforeTheLoopsCap) {
  World world = load("cubejam");
  ASSERT_FALSE(world.bodies.empty());
  FrameLoop sim(world);
  for (int f = 1; f <= 10; ++f) {
    const FrameStats s = sim.step();
    EXPECT_LT(s.position_iterations, world.settings.solver.max_position_iterations) << "frame " << f;
    EXPECT_EQ(s.warnings, 0) << "frame " << f;
  }
  EXPECT_TRUE(collision::find_overlaps(world, 1e-6).empty());
}

TEST(PaperScenes, HybridAsksForOneBouncePerPair) {
  const World world = load("hybrid");
  EXPECT_EQ(world.settings.solver.hybrid_max_collisions, 1);
}

TEST(PaperScenes, PendulumIsAChainHungFromTheWorld) {
  const World world = load("pendulum");
  ASSERT_EQ(world.joints.size(), 6u);
  int to_world = 0;
  for (const Joint& j : world.joints) to_world += j.body_b < 0 ? 1 : 0;
  EXPECT_EQ(to_world, 1);
}

TEST(PaperScenes, WallHasTwoBlastWaves) {
  const World world = load("wall");
  ASSERT_EQ(world.events.size(), 2u);
  EXPECT_LT(world.events[0].frame, world.events[1].frame);
}

// A pendulum of rigid links keeps every joint together (equation 26) while
// it swings for two seconds.
TEST(PaperScenes, PendulumStaysLinked) {
  World world = load("pendulum");
  FrameLoop sim(world);
  for (int f = 0; f < 60; ++f) sim.step();
  for (const Joint& j : world.joints) {
    const Body& a = world.bodies[static_cast<size_t>(j.body_a)];
    const Vec3 pa = a.x + a.q * j.anchor_a;
    const Vec3 pb = j.body_b < 0 ? j.anchor_b
                                 : Vec3(world.bodies[static_cast<size_t>(j.body_b)].x +
                                        world.bodies[static_cast<size_t>(j.body_b)].q * j.anchor_b);
    EXPECT_LT((pa - pb).norm(), 1e-3);
  }
  // It fell: released horizontal, the free end is well below the pivot.
  EXPECT_LT(world.bodies.back().x.z(), 7.0);
}

}  // namespace
}  // namespace oba
