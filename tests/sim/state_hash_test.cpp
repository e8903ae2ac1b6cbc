// The state hash (world/state_hash.h) follows its documented algorithm, so
// that it can be recomputed outside oba, and sees every bit of every state
// component. The expected numbers were computed independently in Python
// (struct.pack('<d', v) fed to FNV-1a 64, shifted right by 11).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <utility>

#include "oba/world/state_hash.h"

namespace oba {
namespace {

World one_body() {
  World w;
  Body b;
  b.x = Vec3(1, 2, 3);
  b.q = Quat::Identity();
  b.p = Vec3(0.5, 0, -0.25);
  b.l = Vec3(0, 0, 0);
  w.bodies.push_back(b);
  return w;
}

TEST(StateHash, EmptyWorldIsTheOffsetBasisTopBits) {
  EXPECT_EQ(state_hash(World{}), 0xcbf29ce484222325ULL >> 11);
  EXPECT_EQ(state_hash(World{}), 7175771991868484ULL);
}

TEST(StateHash, MatchesTheDocumentedAlgorithm) {
  World w = one_body();
  EXPECT_EQ(state_hash(w), 7363803570432998ULL);
  // -0.0 is another bit pattern than 0.0.
  w.bodies[0].l.z() = -0.0;
  EXPECT_EQ(state_hash(w), 7363734850956235ULL);
}

TEST(StateHash, FitsADoubleExactly) {
  const std::uint64_t h = state_hash(one_body());
  EXPECT_LT(h, std::uint64_t{1} << 53);
  EXPECT_EQ(static_cast<std::uint64_t>(static_cast<double>(h)), h);
}

// Each of the 13 doubles, changed in its last bit, gives another hash; so
// does the order of the bodies.
TEST(StateHash, SeesEveryComponent) {
  const World base = one_body();
  std::set<std::uint64_t> seen{state_hash(base)};
  for (int k = 0; k < 13; ++k) {
    World w = base;
    Body& b = w.bodies[0];
    double* c = k < 3 ? &b.x[k] : k == 3 ? &b.q.w() : k < 7 ? &b.q.coeffs()[k - 4] : k < 10 ? &b.p[k - 7] : &b.l[k - 10];
    *c = std::nextafter(*c, 10.0);
    EXPECT_TRUE(seen.insert(state_hash(w)).second) << "component " << k;
  }
  World two = base;
  two.bodies.push_back(base.bodies[0]);
  two.bodies[1].x = Vec3(4, 5, 6);
  World swapped = two;
  std::swap(swapped.bodies[0], swapped.bodies[1]);
  EXPECT_NE(state_hash(two), state_hash(swapped));
}

}  // namespace
}  // namespace oba
