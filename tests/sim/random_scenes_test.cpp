#include "random_pile.h"

namespace oba {
namespace {

// A few small piles in the default suite; random_piles_long_test.cpp has the
// issue's full set.
TEST(RandomPiles, NeverOverlap) { test::run_piles(6, 20, 30, 15); }

}  // namespace
}  // namespace oba
