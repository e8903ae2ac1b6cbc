// KktSystem::solve, in both forms (LinearSystem): iterative refinement reaches at least
// ‖K₀ sol − b‖∞ ≤ 1e-14 + 1e-13·‖b‖∞ (docs/qp.md), on an ill-conditioned
// quasi-definite system of the kind late interior-point iterations produce,
// and is deterministic.
#include "oba/qp/kkt_system.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstring>
#include <vector>

namespace oba::qp {
namespace {

class KktSystemForms : public ::testing::TestWithParam<LinearSystem> {};

TEST_P(KktSystemForms, RefinementReachesItsToleranceOnAnIllConditionedSystem) {
  constexpr int n = 8, m = 6;
  // P: curvature over nine orders of magnitude, two directions without any
  // (like the position QP's plane variables).
  std::vector<Eigen::Triplet<double>> p_entries;
  const double curvature[n] = {1.0, 1e-3, 1e-6, 1e-9, 4.0, 0.0, 0.0, 2.5};
  for (int j = 0; j < n; ++j)
    if (curvature[j] != 0.0) p_entries.emplace_back(j, j, curvature[j]);
  p_entries.emplace_back(0, 4, 0.5);
  p_entries.emplace_back(3, 7, 1e-10);
  EigenSparse p_built(n, n);
  p_built.setFromTriplets(p_entries.begin(), p_entries.end());
  const SparseMatrix P(p_built);
  // A: rows of mixed scale that cover the directions without curvature.
  std::vector<Eigen::Triplet<double>> a_entries;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j)
      if ((i * 3 + j * 5) % 4 != 0) a_entries.emplace_back(i, j, std::cos(1.0 + i * n + j) * std::pow(10.0, (i % 3) - 1));
  a_entries.emplace_back(0, 5, 1.0);
  a_entries.emplace_back(1, 6, -1.0);
  EigenSparse a_built(m, n);
  a_built.setFromTriplets(a_entries.begin(), a_entries.end());
  const SparseMatrix A(a_built);
  // Diagonals as near the optimum: z/s of active bounds huge, of inactive
  // ones tiny; E = s/z tiny on active rows, huge on inactive ones, 0 on an
  // equality.
  Eigen::VectorXd dx(n), e(m);
  dx << 1e10, 0.0, 1e-8, 0.0, 3.0, 0.0, 1e-12, 1e6;
  e << 1e-14, 0.0, 1e8, 1e-9, 1e-3, 1e-16;

  KktSystem kkt;
  kkt.setup(P, A, GetParam());
  ASSERT_TRUE(kkt.factorize(dx, e, 1e-10, 1e-10));

  // K₀, dense, for an independent residual.
  Eigen::MatrixXd k0 = Eigen::MatrixXd::Zero(n + m, n + m);
  const Eigen::MatrixXd pd = Eigen::MatrixXd(P).selfadjointView<Eigen::Upper>();
  k0.topLeftCorner(n, n) = pd;
  k0.topLeftCorner(n, n).diagonal() += dx;
  k0.topRightCorner(n, m) = Eigen::MatrixXd(A).transpose();
  k0.bottomLeftCorner(m, n) = Eigen::MatrixXd(A);
  k0.bottomRightCorner(m, m).diagonal() = -e;

  for (int trial = 0; trial < 4; ++trial) {
    Eigen::VectorXd bx(n), by(m);
    for (int j = 0; j < n; ++j) bx[j] = std::sin(1.0 + trial * 17 + j) * std::pow(10.0, trial - 2);
    for (int i = 0; i < m; ++i) by[i] = std::cos(2.0 + trial * 13 + i);
    Eigen::VectorXd x(n), y(m);
    const double reported = kkt.solve(bx, by, x, y);
    Eigen::VectorXd sol(n + m), b(n + m);
    sol << x, y;
    b << bx, by;
    const double b_norm = b.lpNorm<Eigen::Infinity>();
    const double residual = (k0 * sol - b).lpNorm<Eigen::Infinity>();
    // The dense product rounds differently from the sparse one: a few ulps of
    // the largest term of a row, ‖K₀‖·‖sol‖, are allowed on top.
    const double rounding = 64 * 1.1e-16 * k0.cwiseAbs().rowwise().sum().maxCoeff() * sol.lpNorm<Eigen::Infinity>();
    EXPECT_LE(residual, 1e-14 + 1e-13 * b_norm + rounding) << "trial " << trial;
    EXPECT_LE(reported, (1e-14 + 1e-13 * b_norm) / std::max(1.0, b_norm)) << "trial " << trial;

    // Same inputs, bit-identical outputs.
    Eigen::VectorXd x2(n), y2(m);
    kkt.solve(bx, by, x2, y2);
    EXPECT_EQ(0, std::memcmp(x.data(), x2.data(), sizeof(double) * n));
    EXPECT_EQ(0, std::memcmp(y.data(), y2.data(), sizeof(double) * m));
  }
}

// The symbolic analysis is kept while the form and the patterns hold, and
// redone when either changes.
TEST_P(KktSystemForms, KeepsTheAnalysisWhileThePatternHolds) {
  EigenSparse p_built(3, 3), a_built(2, 3);
  p_built.insert(0, 0) = 1.0;
  p_built.insert(1, 1) = 2.0;
  a_built.insert(0, 0) = 1.0;
  a_built.insert(0, 2) = -1.0;
  a_built.insert(1, 1) = 3.0;
  a_built.insert(1, 2) = 1.0;
  const SparseMatrix P(p_built);
  SparseMatrix A(a_built);
  KktSystem kkt;
  kkt.setup(P, A, GetParam());
  A.coeffRef(1, 2) = 4.0;  // new values, same pattern
  kkt.setup(P, A, GetParam());
  EXPECT_EQ(kkt.analyses(), 1);
  const Eigen::VectorXd dx = Eigen::VectorXd::Constant(3, 0.5), e = Eigen::VectorXd::Constant(2, 0.25);
  ASSERT_TRUE(kkt.factorize(dx, e, 1e-10, 1e-10));
  Eigen::VectorXd bx(3), by(2), x(3), y(2);
  bx << 1.0, -2.0, 0.5;
  by << 0.25, 1.0;
  kkt.solve(bx, by, x, y);
  // The solution of K₀ [x; y] = [bx; by] with the new value of A.
  EXPECT_NEAR((Eigen::MatrixXd(P).selfadjointView<Eigen::Upper>() * x + dx.cwiseProduct(x) + A.transpose() * y - bx).norm(), 0.0, 1e-14);
  EXPECT_NEAR((A * x - e.cwiseProduct(y) - by).norm(), 0.0, 1e-14);

  a_built.insert(0, 1) = 1.0;  // a new pattern
  A = a_built;
  kkt.setup(P, A, GetParam());
  EXPECT_EQ(kkt.analyses(), 2);
  const LinearSystem other =
      GetParam() == LinearSystem::QuasiDefinite ? LinearSystem::NormalEquations : LinearSystem::QuasiDefinite;
  kkt.setup(P, A, other);
  EXPECT_EQ(kkt.analyses(), 3);
}

INSTANTIATE_TEST_SUITE_P(BothForms, KktSystemForms,
                         ::testing::Values(LinearSystem::QuasiDefinite, LinearSystem::NormalEquations));

}  // namespace
}  // namespace oba::qp
