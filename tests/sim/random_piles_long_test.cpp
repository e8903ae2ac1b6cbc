#include "random_pile.h"

namespace oba {
namespace {

// 50 random piles of 20 to 100 bodies, 60 frames each (CTest label "long").
TEST(RandomPilesLong, FiftyPilesNeverOverlap) { test::run_piles(50, 20, 100, 60); }

}  // namespace
}  // namespace oba
