#include "random_pile.h"

namespace oba {
namespace {

// A few small piles in the default suite; random_piles_long_test.cpp has the
// issue's full set. Recoveries are allowed here, unlike there: the position
// loop of scene 3 (26 bodies) stops at its iteration cap in frame 12, and
// this suite checks the overlap, which a recovery must not give up.
TEST(RandomPiles, NeverOverlap) { test::run_piles(6, 20, 30, 15, false); }

}  // namespace
}  // namespace oba
