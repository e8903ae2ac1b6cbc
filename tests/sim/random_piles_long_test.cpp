#include "random_pile.h"

namespace oba {
namespace {

// The 50 random piles of 20 to 100 bodies, 60 frames each (CTest
// label "long"), one test per scene so that ctest -j runs them side by side.
// 60 frames: the highest layer of 100 bodies starts 5.3 m up and lands in
// about 30 frames, at up to 9 m/s; one that lands on the floor bounces
// (ε = 0.3) and flies some 17 frames more (seed 46: a body in contact
// from frame 49 on, 14 frames in all). So every body should be in the pile
// for 10 frames or more; the test checks that, lest a shorter run check
// bodies that are still falling.
class RandomPilesLong : public ::testing::TestWithParam<int> {};

TEST_P(RandomPilesLong, NeverOverlap) {
  const int seed = GetParam();
  const int fewest = test::run_pile(seed, test::pile_size(seed, 50, 20, 100), 60, true);
  if (!HasFailure()) {
    EXPECT_GE(fewest, 10) << "some body touched nothing for most of the run";
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomPilesLong, ::testing::Range(0, 50));

}  // namespace
}  // namespace oba
