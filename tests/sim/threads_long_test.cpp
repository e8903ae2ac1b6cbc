// The thread count changes nothing on the crowded scenes (docs/frame-loop.md):
// long runs, CTest label "long".
#include <gtest/gtest.h>

#include <string>

#include "oba/scene/scene_loader.h"
#include "oba/sim/simulation.h"

namespace oba {
namespace {

std::vector<Body> run_on_threads(const std::string& scene, int frames, int threads) {
  Result<World> loaded = load_scene_file(std::string(OBA_SOURCE_DIR) + "/scenes/" + scene + ".json");
  EXPECT_TRUE(loaded.ok()) << loaded.error();
  if (!loaded.ok()) return {};
  World w = std::move(loaded).value();
  w.settings.solver.threads = threads;
  Simulation sim(w);
  for (int f = 0; f < frames; ++f) sim.step();
  return w.bodies;
}

void expect_same_on_1_2_4_threads(const std::string& scene, int frames) {
  const std::vector<Body> one = run_on_threads(scene, frames, 1);
  for (int threads : {2, 4}) {
    const std::vector<Body> many = run_on_threads(scene, frames, threads);
    ASSERT_EQ(many.size(), one.size());
    for (size_t i = 0; i < one.size(); ++i) {
      const Body& a = one[i];
      const Body& b = many[i];
      EXPECT_TRUE(a.x == b.x && a.q.coeffs() == b.q.coeffs() && a.p == b.p && a.l == b.l)
          << a.name << " on " << threads << " threads";
    }
  }
}

TEST(ThreadsLong, CubejamsFirst60FramesAreBitIdenticalOnOneTwoAndFourThreads) {
  expect_same_on_1_2_4_threads("cubejam", 60);
}

TEST(ThreadsLong, ManyPilesSettleBitIdenticallyOnOneTwoAndFourThreads) {
  expect_same_on_1_2_4_threads("many-piles", 60);
}

}  // namespace
}  // namespace oba
