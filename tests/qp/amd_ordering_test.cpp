// The QP layer's AMD order (qp/amd_ordering.h) against cholmod_amd, whose
// order it is meant to reproduce on storage of its own: the same
// permutation on random symmetric patterns (sparse, with dense rows, with
// empty columns), a valid permutation, and a smaller pattern after a larger
// one ordered in the storage the larger one left.
#include "oba/qp/amd_ordering.h"

#include <gtest/gtest.h>

#include <cholmod.h>

#include "oba/qp/cholmod_view.h"
#include "oba/qp/problem.h"

#include <algorithm>
#include <random>
#include <vector>

namespace oba::qp {
namespace {

// The upper triangle of a random n×n symmetric pattern: the diagonal, about
// `per_column` random couplings a column, and `dense` rows coupled to
// every other one.
EigenSparse random_upper_pattern(std::mt19937& rng, int n, int per_column, int dense) {
  std::uniform_int_distribution<int> index(0, n - 1);
  std::vector<Eigen::Triplet<double>> entries;
  for (int j = 0; j < n; ++j) entries.emplace_back(j, j, 1.0);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < per_column; ++k) {
      const int i = index(rng);
      if (i != j) entries.emplace_back(std::min(i, j), std::max(i, j), 1.0);
    }
  for (int d = 0; d < dense; ++d) {
    const int i = index(rng);
    for (int j = 0; j < n; ++j)
      if (j != i) entries.emplace_back(std::min(i, j), std::max(i, j), 1.0);
  }
  EigenSparse upper(n, n);
  upper.setFromTriplets(entries.begin(), entries.end(), [](double a, double) { return a; });
  upper.makeCompressed();
  return upper;
}

std::vector<int> cholmod_order(EigenSparse& upper) {
  cholmod_common common;
  cholmod_start(&common);
  cholmod_sparse view = upper_triangle_view(upper);
  std::vector<int> order(static_cast<std::size_t>(upper.rows()));
  EXPECT_EQ(cholmod_amd(&view, nullptr, 0, order.data(), &common), 1);
  cholmod_finish(&common);
  return order;
}

std::vector<int> oba_order(AmdOrdering& amd, const EigenSparse& upper) {
  const auto n = static_cast<std::size_t>(upper.cols());
  amd.compute(static_cast<int>(n), {upper.outerIndexPtr(), n + 1},
              {upper.innerIndexPtr(), static_cast<std::size_t>(upper.nonZeros())});
  return {amd.order().begin(), amd.order().end()};
}

TEST(AmdOrdering, GivesCholmodAmdsOrder) {
  std::mt19937 rng(7);
  AmdOrdering amd;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial * 17 % 400;
    EigenSparse upper = random_upper_pattern(rng, n, trial % 5, trial % 7 == 3 ? 2 : 0);
    const std::vector<int> order = oba_order(amd, upper);
    EXPECT_EQ(order, cholmod_order(upper)) << "trial " << trial << ", n = " << n;
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k < n; ++k) ASSERT_EQ(sorted[static_cast<std::size_t>(k)], k) << "not a permutation";
  }
}

TEST(AmdOrdering, IgnoresEntriesBelowTheDiagonal) {
  std::mt19937 rng(11);
  EigenSparse upper = random_upper_pattern(rng, 60, 3, 0);
  EigenSparse full = upper.selfadjointView<Eigen::Upper>();
  full.makeCompressed();
  AmdOrdering amd;
  EXPECT_EQ(oba_order(amd, full), oba_order(amd, upper));
}

TEST(AmdOrdering, OrdersASmallerPatternInTheStorageOfALargerOne) {
  std::mt19937 rng(3);
  EigenSparse large = random_upper_pattern(rng, 300, 4, 1);
  EigenSparse small = random_upper_pattern(rng, 120, 3, 0);
  AmdOrdering amd;
  oba_order(amd, large);
  const int* storage = amd.order().data();
  const std::vector<int> order = oba_order(amd, small);
  EXPECT_EQ(amd.order().data(), storage);
  EXPECT_EQ(order, cholmod_order(small));
}

TEST(AmdOrdering, AnEmptyMatrixHasAnEmptyOrder) {
  AmdOrdering amd;
  const int outer[] = {0};
  amd.compute(0, outer, {});
  EXPECT_TRUE(amd.order().empty());
}

}  // namespace
}  // namespace oba::qp
