// The paper's Stack (scenes/stack.json): ten cubes into a shaft come to
// complete rest and stay there (CTest label "long").
#include <gtest/gtest.h>

#include "oba/collision/close_pairs.h"
#include "oba/scene/scene_loader.h"
#include "oba/sim/frame_loop.h"

namespace oba {
namespace {

TEST(StackLong, TenCubesComeToRestAndStay) {
  Result<World> loaded = load_scene_file(std::string(OBA_SOURCE_DIR) + "/scenes/stack.json");
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  World w = std::move(loaded).value();
  FrameLoop sim(w);
  for (int f = 1; f <= 300; ++f) {
    sim.step();
    ASSERT_TRUE(collision::find_overlaps(w, 1e-6).empty()) << "frame " << f;
  }
  std::vector<Vec3> last;
  for (const Body& b : w.bodies) last.push_back(b.x);
  for (int f = 1; f <= 300; ++f) {
    sim.step();
    for (size_t i = 0; i < w.bodies.size(); ++i) {
      ASSERT_LT((w.bodies[i].x - last[i]).norm(), 1e-6) << w.bodies[i].name << " moved in rest frame " << f;
      last[i] = w.bodies[i].x;
    }
  }
}

}  // namespace
}  // namespace oba
