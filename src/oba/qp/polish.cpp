#include "oba/qp/polish.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/SparseCholesky>

namespace oba::qp {
namespace {

constexpr double kRegularisation = 1e-10;
constexpr int kRefinementSteps = 4;

// An active constraint: a row of A (index < m) or a variable bound (m + j),
// held at `value`.
struct Active {
  int index;
  double value;
  bool lower;  // at its lower bound (dual ≥ 0) or its upper one (dual ≤ 0)
  bool equality;
};

}  // namespace

bool polish(const Problem& p, Result& result, double tolerance) {
  if (result.status != Status::Optimal || result.x.size() != p.num_variables()) return false;
  const int n = p.num_variables(), m = p.num_constraints();
  const Eigen::VectorXd ax = p.A * result.x;

  // Active set: equalities always; an inequality where its dual outweighs its slack.
  std::vector<Active> active;
  auto classify = [&](int index, double value, double lo, double hi, double dual) {
    if (lo == hi) {
      active.push_back({index, hi, true, true});
    } else if (std::isfinite(lo) && dual > value - lo) {
      active.push_back({index, lo, true, false});
    } else if (std::isfinite(hi) && -dual > hi - value) {
      active.push_back({index, hi, false, false});
    }
  };
  for (int i = 0; i < m; ++i) classify(i, ax[i], p.l[i], p.u[i], result.y[i]);
  for (int j = 0; j < n; ++j) classify(m + j, result.x[j], p.xl[j], p.xu[j], result.z[j]);
  const int k = static_cast<int>(active.size());

  // K = [P + δI, Cᵀ; C, −δI], upper triangle, in column order.
  const SparseMatrix at = p.A.transpose();  // column i of at is row i of A
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(p.P.nonZeros() + n + k + p.A.nonZeros()));
  for (int c = 0; c < n; ++c) {
    for (SparseMatrix::InnerIterator it(p.P, c); it; ++it) entries.emplace_back(it.row(), c, it.value());
    entries.emplace_back(c, c, kRegularisation);
  }
  for (int r = 0; r < k; ++r) {
    const int col = n + r;
    const Active& a = active[static_cast<size_t>(r)];
    if (a.index < m) {
      for (SparseMatrix::InnerIterator it(at, a.index); it; ++it) entries.emplace_back(it.row(), col, it.value());
    } else {
      entries.emplace_back(a.index - m, col, 1.0);
    }
    entries.emplace_back(col, col, -kRegularisation);
  }
  SparseMatrix kkt(n + k, n + k);
  kkt.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper> ldlt(kkt);
  if (ldlt.info() != Eigen::Success) return false;

  Eigen::VectorXd rhs(n + k);
  rhs.head(n) = -p.q;
  for (int r = 0; r < k; ++r) rhs[n + r] = active[static_cast<size_t>(r)].value;
  // The unregularised system, for the refinement residual.
  auto apply = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(n + k);
    out.head(n) = p.P.selfadjointView<Eigen::Upper>() * v.head(n);
    for (int r = 0; r < k; ++r) {
      const Active& a = active[static_cast<size_t>(r)];
      double row = 0.0;
      if (a.index < m) {
        for (SparseMatrix::InnerIterator it(at, a.index); it; ++it) {
          row += it.value() * v[it.row()];
          out[it.row()] += it.value() * v[n + r];
        }
      } else {
        row = v[a.index - m];
        out[a.index - m] += v[n + r];
      }
      out[n + r] = row;
    }
    return out;
  };
  Eigen::VectorXd sol = ldlt.solve(rhs);
  for (int step = 0; step < kRefinementSteps; ++step) sol += ldlt.solve(rhs - apply(sol));
  if (!sol.allFinite()) return false;

  // The multipliers w of Px + q + Cᵀw = 0 are minus the duals of Px + q − Aᵀy − z = 0.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m), z = Eigen::VectorXd::Zero(n);
  for (int r = 0; r < k; ++r) {
    const Active& a = active[static_cast<size_t>(r)];
    const double dual = -sol[n + r];
    if (!a.equality && (a.lower ? dual < -tolerance : dual > tolerance)) return false;  // wrong sign
    (a.index < m ? y[a.index] : z[a.index - m]) = dual;
  }
  const Eigen::VectorXd x = sol.head(n);
  const Residuals polished = compute_residuals(p, x, y, z);
  const Residuals& before = result.residuals;
  if (polished.primal_relative > std::max(tolerance, before.primal_relative) ||
      polished.dual_relative > std::max(tolerance, before.dual_relative)) {
    return false;
  }
  result.x = x;
  result.y = y;
  result.z = z;
  result.residuals = polished;
  result.objective = p.objective(x);
  return true;
}

}  // namespace oba::qp
