// Fixed state hashes (world/state_hash.h) of two bundled scenes after a few
// frames: any change of results, however small, fails here at once, where
// the scene tests' invariants (no overlap, rest) would let it pass.
//
// A change that is meant to change results (a new stopping rule, another QP
// path) updates the numbers on purpose: run
//     build/release/src/cli/oba run scenes/stack.json --frames 30 -q --hash
//     build/release/src/cli/oba run scenes/pendulum.json --frames 60 -q --hash
// and put the printed hashes below, saying in the commit message why the
// results changed. A change that is not meant to (a speed-up, a refactoring)
// must leave them as they are.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "oba/scene/scene_loader.h"
#include "oba/sim/frame_loop.h"
#include "oba/world/state_hash.h"

namespace oba {
namespace {

struct SceneHash {
  const char* scene;
  int frames;
  std::uint64_t hash;  // after `frames` frames
};

// The Stack's cubes land on each other from frame 10 on (contacts, impulses,
// rollbacks); the Pendulum's joints take the joint correction's QP.
constexpr SceneHash kHashes[] = {{"stack", 30, 4374629192576939ULL}, {"pendulum", 60, 3717844600673689ULL}};

class SceneHashes : public ::testing::TestWithParam<SceneHash> {};

TEST_P(SceneHashes, FixedAfterItsFrames) {
  const SceneHash& c = GetParam();
  Result<World> loaded = load_scene_file(std::string(OBA_SOURCE_DIR) + "/scenes/" + c.scene + ".json");
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  World world = std::move(loaded).value();
  FrameLoop sim(world);
  FrameStats s;
  for (int f = 0; f < c.frames; ++f) {
    s = sim.step();
    ASSERT_EQ(s.state_hash, state_hash(world)) << "frame " << s.frame;  // the stats.csv column
  }
  EXPECT_EQ(s.state_hash, c.hash) << c.scene << " after " << c.frames
                                  << " frames: results changed (see this file's head to update on purpose)";
}

INSTANTIATE_TEST_SUITE_P(Bundled, SceneHashes, ::testing::ValuesIn(kHashes),
                         [](const ::testing::TestParamInfo<SceneHash>& p) { return std::string(p.param.scene); });

}  // namespace
}  // namespace oba
