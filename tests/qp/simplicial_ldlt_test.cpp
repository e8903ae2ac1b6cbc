// The QP layer's own LDLᵀ (qp/simplicial_ldlt.h) against Eigen's
// SimplicialLDLT, the library reference it replaces: on random symmetric
// quasi-definite matrices of the KKT systems' shape it gives the same D and
// the same solution to the bit, keeps its analysis when a second pattern
// comes and goes, and reports a zero pivot.
#include "oba/qp/simplicial_ldlt.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include <random>
#include <vector>

namespace oba::qp {
namespace {

using Reference = Eigen::SimplicialLDLT<EigenSparse, Eigen::Upper, Eigen::NaturalOrdering<int>>;

// The upper triangle of K = [H, Aᵀ; A, −E] in a random symmetric order:
// H (n×n) positive definite with random off-diagonal couplings, A (m×n)
// with `per_row` nonzeros a row, E > 0, so that K is quasi-definite.
EigenSparse random_quasi_definite(std::mt19937& rng, int n, int m, int per_row) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> column(0, n - 1);
  std::vector<Eigen::Triplet<double>> entries;
  for (int j = 0; j < n; ++j) entries.emplace_back(j, j, 4.0 + u(rng));
  for (int k = 0; k < n; ++k) {
    const int a = column(rng), b = column(rng);
    if (a != b) entries.emplace_back(std::min(a, b), std::max(a, b), 0.5 * u(rng));
  }
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < per_row; ++k) entries.emplace_back(column(rng), n + i, u(rng));
    entries.emplace_back(n + i, n + i, -(0.1 + 0.05 * (u(rng) + 1.0)));
  }
  EigenSparse upper(n + m, n + m);
  upper.setFromTriplets(entries.begin(), entries.end());
  // A random symmetric permutation, as AMD's would be.
  std::vector<int> order(static_cast<size_t>(n + m));
  for (int k = 0; k < n + m; ++k) order[static_cast<size_t>(k)] = k;
  std::shuffle(order.begin(), order.end(), rng);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm(n + m);
  for (int k = 0; k < n + m; ++k) perm.indices()[k] = order[static_cast<size_t>(k)];
  EigenSparse permuted(n + m, n + m);
  permuted.selfadjointView<Eigen::Upper>() = upper.selfadjointView<Eigen::Upper>().twistedBy(perm);
  permuted.makeCompressed();
  return permuted;
}

SparseView view(const EigenSparse& a) {
  return SparseView(a.rows(), a.cols(), a.nonZeros(), a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr());
}

// Factors and solves `a` with both and expects the same bits.
void expect_same_as_reference(SimplicialLdlt& ours, const EigenSparse& a, std::mt19937& rng) {
  Reference reference;
  reference.compute(a);
  ASSERT_EQ(reference.info(), Eigen::Success);
  ASSERT_TRUE(ours.factorize(view(a)));
  ASSERT_EQ(ours.size(), a.rows());
  const Eigen::VectorXd& d = reference.vectorD();
  for (Eigen::Index k = 0; k < d.size(); ++k) ASSERT_EQ(ours.diagonal()[static_cast<size_t>(k)], d[k]) << "pivot " << k;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd b(a.rows());
  for (Eigen::Index k = 0; k < b.size(); ++k) b[k] = u(rng);
  const Eigen::VectorXd expected = reference.solve(b);
  Eigen::VectorXd x = b;
  ours.solve(x);
  for (Eigen::Index k = 0; k < b.size(); ++k) ASSERT_EQ(x[k], expected[k]) << "entry " << k;
  // And it solves the system itself, not only Eigen's answer (the full
  // matrix: the permuted triangle's columns are not sorted, which Eigen's
  // selfadjoint product assumes).
  const EigenSparse full = a.selfadjointView<Eigen::Upper>();
  const Eigen::VectorXd residual = full * x - b;
  EXPECT_LT(residual.lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(SimplicialLdlt, FactorsAndSolvesAsEigensSimplicialLdltToTheBit) {
  std::mt19937 rng(31);
  SimplicialLdlt ours;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 6 + 6 * (trial % 7), m = 3 * n / 2;
    const EigenSparse a = random_quasi_definite(rng, n, m, 2 + trial % 5);
    ours.analyse(view(a));
    expect_same_as_reference(ours, a, rng);
  }
}

TEST(SimplicialLdlt, KeepsItsAnalysisForNewValuesAndAfterALargerPattern) {
  std::mt19937 rng(7);
  const EigenSparse small = random_quasi_definite(rng, 30, 45, 3);
  const EigenSparse large = random_quasi_definite(rng, 120, 180, 4);
  SimplicialLdlt ours;
  ours.analyse(view(small));
  expect_same_as_reference(ours, small, rng);
  // New values on the same pattern: factor again without a new analysis.
  EigenSparse rescaled = small;
  for (int q = 0; q < rescaled.nonZeros(); ++q) rescaled.valuePtr()[q] *= 1.5;
  expect_same_as_reference(ours, rescaled, rng);
  // A larger pattern, then the small one again: the arrays only grew.
  ours.analyse(view(large));
  expect_same_as_reference(ours, large, rng);
  ours.analyse(view(small));
  expect_same_as_reference(ours, small, rng);
}

TEST(SimplicialLdlt, ReportsAZeroPivot) {
  // [1 1; 1 1] has D = (1, 0).
  EigenSparse a(2, 2);
  a.insert(0, 0) = 1.0;
  a.insert(0, 1) = 1.0;
  a.insert(1, 1) = 1.0;
  a.makeCompressed();
  SimplicialLdlt ours;
  ours.analyse(view(a));
  EXPECT_FALSE(ours.factorize(view(a)));
}

}  // namespace
}  // namespace oba::qp
