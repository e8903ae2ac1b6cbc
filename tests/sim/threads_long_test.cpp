// The thread count changes nothing on the crowded scenes (docs/frame-loop.md):
// long runs, CTest label "long".
#include <gtest/gtest.h>

#include "thread_determinism.h"

namespace oba {
namespace {

TEST(ThreadsLong, CubejamsFirst60FramesAreBitIdenticalOnOneTwoAndFourThreads) {
  test::expect_same_on_1_2_4_threads("cubejam", 60);
}

TEST(ThreadsLong, ManyPilesSettleBitIdenticallyOnOneTwoAndFourThreads) {
  test::expect_same_on_1_2_4_threads("many-piles", 60);
}

}  // namespace
}  // namespace oba
