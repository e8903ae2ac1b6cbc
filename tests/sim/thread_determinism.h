// Runs a bundled scene on several thread counts and compares the results
// bit for bit (docs/frame-loop.md: threads), for the fast and the long tests.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "oba/scene/scene_loader.h"
#include "oba/sim/frame_loop.h"

namespace oba::test {

// Whether two bodies' states are the same to the bit.
inline bool same_state(const Body& a, const Body& b) {
  return a.x == b.x && a.q.coeffs() == b.q.coeffs() && a.p == b.p && a.l == b.l;
}

// The bodies' states after `frames` frames of a bundled scene on `threads` threads.
inline std::vector<Body> run_on_threads(const std::string& scene, int frames, int threads) {
  Result<World> loaded = load_scene_file(std::string(OBA_SOURCE_DIR) + "/scenes/" + scene + ".json");
  EXPECT_TRUE(loaded.ok()) << loaded.error();
  if (!loaded.ok()) return {};
  World w = std::move(loaded).value();
  w.settings.solver.threads = threads;
  FrameLoop sim(w);
  EXPECT_EQ(sim.threads(), threads);
  for (int f = 0; f < frames; ++f) sim.step();
  return w.bodies;
}

inline void expect_same_on_1_2_4_threads(const std::string& scene, int frames) {
  const std::vector<Body> one = run_on_threads(scene, frames, 1);
  for (int threads : {2, 4}) {
    const std::vector<Body> many = run_on_threads(scene, frames, threads);
    ASSERT_EQ(many.size(), one.size());
    for (size_t i = 0; i < one.size(); ++i) {
      EXPECT_TRUE(same_state(one[i], many[i])) << one[i].name << " on " << threads << " threads";
    }
  }
}

}  // namespace oba::test
