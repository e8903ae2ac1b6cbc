// The supernodal factorisation of the normal equations (qp/supernodal_cholesky.h)
// against Eigen's simplicial LLᵀ, the library reference: on random sparse
// positive definite matrices of the stage QPs' shape (blocks of 6 body and
// 3 plane variables coupled along a random contact graph), it solves to the
// reference's answer, refactors new values on the kept analysis, reports a
// matrix that is not positive definite, and repeats itself bit for bit.
#include "oba/qp/supernodal_cholesky.h"

#include "oba/qp/cholmod_view.h"
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include <random>
#include <vector>

namespace oba::qp {
namespace {

using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// A random matrix of `bodies` 6-blocks and `pairs` 3-blocks, each pair
// coupled to two bodies (dense blocks), made positive definite by a
// dominant diagonal; `shift` is subtracted from the diagonal.
Sparse random_normal_equations(std::mt19937& rng, int bodies, int pairs, double shift = 0.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> body(0, bodies - 1);
  const int n = 6 * bodies + 3 * pairs;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);  // small enough to build densely
  for (int p = 0; p < pairs; ++p) {
    const int a = body(rng);
    int b = body(rng);
    if (b == a) b = (a + 1) % bodies;
    const int pp = 6 * bodies + 3 * p;
    for (int r = 0; r < 4; ++r) {  // four rows through body a or b and the pair: rank-one cliques
      Eigen::VectorXd row = Eigen::VectorXd::Zero(n);
      for (int k = 0; k < 6; ++k) row[6 * (r % 2 == 0 ? a : b) + k] = u(rng);
      for (int k = 0; k < 3; ++k) row[pp + k] = u(rng);
      dense += 3.0 * row * row.transpose();
    }
  }
  for (int k = 0; k < n; ++k) dense(k, k) += 1.0 + std::abs(u(rng)) - shift;
  const Eigen::MatrixXd upper = dense.triangularView<Eigen::Upper>();
  return upper.sparseView();
}

struct Common {
  Common() {
    cholmod_start(&c);
    c.print = 0;
  }
  ~Common() { cholmod_finish(&c); }
  cholmod_common c;
};

Eigen::VectorXd reference_solve(const Sparse& upper, const Eigen::VectorXd& b) {
  Eigen::SimplicialLLT<Sparse, Eigen::Upper> llt(upper);
  EXPECT_EQ(llt.info(), Eigen::Success);
  return llt.solve(b);
}

double relative(const Eigen::VectorXd& x, const Eigen::VectorXd& reference) {
  return (x - reference).lpNorm<Eigen::Infinity>() / std::max(1.0, reference.lpNorm<Eigen::Infinity>());
}

TEST(SupernodalCholesky, SolvesAsTheSimplicialReferenceOnRandomStageShapedMatrices) {
  std::mt19937 rng(7);
  Common common;
  for (int trial = 0; trial < 60; ++trial) {
    const int bodies = 1 + trial % 17, pairs = trial % 3 == 0 ? 0 : bodies + trial % 23;
    Sparse m = random_normal_equations(rng, bodies, pairs);
    cholmod_sparse a = upper_triangle_view(m);
    SupernodalCholesky f;
    f.analyse(&a, &common.c);
    ASSERT_TRUE(f.factorize(&a)) << "trial " << trial;
    Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(m.rows(), [&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
    Eigen::VectorXd x = b;
    f.solve(x);
    EXPECT_LE(relative(x, reference_solve(m, b)), 1e-10) << "trial " << trial;
    const Eigen::VectorXd residual = m.selfadjointView<Eigen::Upper>() * x - b;
    EXPECT_LE(residual.lpNorm<Eigen::Infinity>(), 1e-10 * std::max(1.0, b.lpNorm<Eigen::Infinity>())) << "trial " << trial;
  }
}

TEST(SupernodalCholesky, RefactorsNewValuesOnTheKeptAnalysis) {
  std::mt19937 rng(11);
  Common common;
  Sparse m = random_normal_equations(rng, 12, 30);
  cholmod_sparse a = upper_triangle_view(m);
  SupernodalCholesky f;
  f.analyse(&a, &common.c);
  for (int round = 0; round < 5; ++round) {
    // Same pattern, new values: scale each entry and lift the diagonal.
    std::uniform_real_distribution<double> scale(0.5, 2.0);
    for (int j = 0; j < m.outerSize(); ++j)
      for (Sparse::InnerIterator it(m, j); it; ++it) it.valueRef() *= it.row() == it.col() ? 3.0 : scale(rng);
    ASSERT_TRUE(f.factorize(&a)) << "round " << round;
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.rows(), -1.0, 2.0);
    Eigen::VectorXd x = b;
    f.solve(x);
    EXPECT_LE(relative(x, reference_solve(m, b)), 1e-10) << "round " << round;
  }
}

TEST(SupernodalCholesky, ReportsAMatrixThatIsNotPositiveDefinite) {
  std::mt19937 rng(3);
  Common common;
  Sparse m = random_normal_equations(rng, 8, 15, /*shift=*/200.0);
  cholmod_sparse a = upper_triangle_view(m);
  SupernodalCholesky f;
  f.analyse(&a, &common.c);
  EXPECT_FALSE(f.factorize(&a));
  // Made definite again, the same object factors it.
  for (int j = 0; j < m.outerSize(); ++j) m.coeffRef(j, j) += 400.0;
  EXPECT_TRUE(f.factorize(&a));
}

TEST(SupernodalCholesky, RepeatsItselfBitForBit) {
  std::mt19937 rng(5);
  Common common;
  Sparse m = random_normal_equations(rng, 40, 90);
  cholmod_sparse a = upper_triangle_view(m);
  SupernodalCholesky first, second;
  first.analyse(&a, &common.c);
  second.analyse(&a, &common.c);
  ASSERT_TRUE(first.factorize(&a));
  ASSERT_TRUE(second.factorize(&a));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.rows(), -3.0, 1.0);
  Eigen::VectorXd x = b, y = b;
  first.solve(x);
  second.solve(y);
  ASSERT_TRUE(first.factorize(&a));
  Eigen::VectorXd z = b;
  first.solve(z);
  EXPECT_EQ(x, y);
  EXPECT_EQ(x, z);
  EXPECT_GT(first.factor_entries(), static_cast<std::size_t>(m.nonZeros()) / 2);
}

}  // namespace
}  // namespace oba::qp
