// The acceleration stage's cone iteration (section 3.2.2, (24)) on the
// paper's Stack while its cubes land: the frames that ran it to its cap of
// 20 solves. Counts, not times.
#include <gtest/gtest.h>

#include "oba/scene/scene_loader.h"
#include "oba/sim/qp_log.h"
#include "oba/sim/frame_loop.h"

namespace oba {
namespace {

// Frames 37-82: ten cubes in the shaft, about 45 contacts, the upper cubes
// landing and sliding on the ones below. Stopping at the tight/slack
// tolerance took 17.4 acceleration QPs a frame, most frames at the cap;
// stopping at the tip moves a frame can show takes far fewer.
TEST(ConeIteration, LandingStackFramesSolveFarBelowTheCap) {
  Result<World> loaded = load_scene_file(std::string(OBA_SOURCE_DIR) + "/scenes/stack.json");
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  World w = std::move(loaded).value();
  ASSERT_EQ(w.settings.solver.acceleration_iterations, 20);
  FrameLoop sim(w);
  QpLog log;
  sim.set_qp_log(&log);
  constexpr int kFirst = 37, kLast = 82;
  for (int f = 1; f <= kLast; ++f) sim.step();
  int solves = 0, capped = 0;
  for (int f = kFirst; f <= kLast; ++f) {
    int in_frame = 0;
    for (const QpRecord& r : log.records) in_frame += (r.frame == f && r.stage == QpStage::kAcceleration) ? 1 : 0;
    solves += in_frame;
    capped += in_frame >= 20 ? 1 : 0;
  }
  const int frames = kLast - kFirst + 1;
  EXPECT_LE(solves, 12 * frames);
  EXPECT_LE(capped, frames / 10);
}

}  // namespace
}  // namespace oba
