#include "oba/qp/polish.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <Eigen/SparseCholesky>

namespace oba::qp {
namespace {

// How hard a polish works: the regularisation δ of its KKT system and the
// rounds it may spend mending the active set.
struct Effort {
  double regularisation;
  int rounds;
  int refinement_steps;  // against the unregularised system
};
// After an interior-point solve the active set is read off a near-optimal
// point and is right or refused at once.
constexpr Effort kAfterSolve{1e-10, 1, 4};
// A guess (polish_guess) needs more: dependent active rows (a face's
// vertices on a flat part, on plane variables of zero curvature) cancel to
// an exact zero pivot at δ = 1e-10, and the guess may miss a few rows.
constexpr Effort kFromGuess{1e-7, 6, 8};

// An active constraint: a row of A (index < m) or a variable bound (m + j),
// held at `value`.
struct Active {
  int index;
  double value;
  bool lower;  // at its lower bound (dual ≥ 0) or its upper one (dual ≤ 0)
  bool equality;
};

// Solves the equality-constrained QP of `active`: the point and, per
// active constraint, its dual (sign convention of solver.h). Returns false
// if the factorisation fails or the point is not finite.
bool solve_on_active_set(const Problem& p, const SparseMatrix& at, const std::vector<Active>& active,
                         const Effort& effort, Eigen::VectorXd& x, Eigen::VectorXd& duals) {
  const double regularisation = effort.regularisation;
  const int n = p.num_variables(), m = p.num_constraints();
  const int k = static_cast<int>(active.size());

  // K = [P + δI, Cᵀ; C, −δI], upper triangle, in column order.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(p.P.nonZeros() + n + k + p.A.nonZeros()));
  for (int c = 0; c < n; ++c) {
    for (SparseMatrix::InnerIterator it(p.P, c); it; ++it) entries.emplace_back(it.row(), c, it.value());
    entries.emplace_back(c, c, regularisation);
  }
  for (int r = 0; r < k; ++r) {
    const int col = n + r;
    const Active& a = active[static_cast<size_t>(r)];
    if (a.index < m) {
      for (SparseMatrix::InnerIterator it(at, a.index); it; ++it) entries.emplace_back(it.row(), col, it.value());
    } else {
      entries.emplace_back(a.index - m, col, 1.0);
    }
    entries.emplace_back(col, col, -regularisation);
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
  for (int step = 0; step < effort.refinement_steps; ++step) sol += ldlt.solve(rhs - apply(sol));
  if (!sol.allFinite()) return false;
  x = sol.head(n);
  // The multipliers w of Px + q + Cᵀw = 0 are minus the duals of Px + q − Aᵀy − z = 0.
  duals = -sol.tail(k);
  return true;
}

bool polish_with(const Problem& p, Result& result, double tolerance, const Effort& effort) {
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

  // The guess can be a little wrong, in two ways, and each round mends
  // both as an active-set method would. Rows that touch in the same plane
  // (a face's vertices against a flat part) are dependent, and the
  // regularised system spreads their force the least-squares way, which can
  // pull on some of them: rows with a dual of the wrong sign are dropped. A
  // row left out that the point then violates is added. Whatever the rounds
  // end with must pass the final checks below.
  const SparseMatrix at = p.A.transpose();  // column i of at is row i of A
  Eigen::VectorXd x, duals;
  std::vector<char> in_set(static_cast<size_t>(n + m), 0);
  for (const Active& a : active) in_set[static_cast<size_t>(a.index)] = 1;
  bool settled = false;
  for (int round = 0; round < effort.rounds && !settled; ++round) {
    if (!solve_on_active_set(p, at, active, effort, x, duals)) return false;
    std::vector<Active> kept;
    kept.reserve(active.size());
    for (size_t r = 0; r < active.size(); ++r) {
      const Active& a = active[r];
      const double dual = duals[static_cast<Eigen::Index>(r)];
      if (a.equality || (a.lower ? dual >= -tolerance : dual <= tolerance)) {
        kept.push_back(a);
      } else {
        in_set[static_cast<size_t>(a.index)] = 0;
      }
    }
    if (kept.size() != active.size()) {
      active = std::move(kept);
      continue;
    }
    // The last round leaves violated rows to the residual check below.
    if (round + 1 == effort.rounds) {
      settled = true;
      break;
    }
    const Eigen::VectorXd ax_now = p.A * x;
    const int before = static_cast<int>(active.size());
    auto add_violated = [&](int index, double value, double lo, double hi) {
      if (in_set[static_cast<size_t>(index)] != 0) return;
      const double slack = tolerance * std::max(1.0, std::abs(value));
      if (value < lo - slack) {
        active.push_back({index, lo, true, false});
        in_set[static_cast<size_t>(index)] = 1;
      } else if (value > hi + slack) {
        active.push_back({index, hi, false, false});
        in_set[static_cast<size_t>(index)] = 1;
      }
    };
    for (int i = 0; i < m; ++i) add_violated(i, ax_now[i], p.l[i], p.u[i]);
    for (int j = 0; j < n; ++j) add_violated(m + j, x[j], p.xl[j], p.xu[j]);
    settled = static_cast<int>(active.size()) == before;
  }
  if (!settled) return false;

  Eigen::VectorXd y = Eigen::VectorXd::Zero(m), z = Eigen::VectorXd::Zero(n);
  for (size_t r = 0; r < active.size(); ++r) {
    const Active& a = active[r];
    (a.index < m ? y[a.index] : z[a.index - m]) = duals[static_cast<Eigen::Index>(r)];
  }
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

}  // namespace

bool polish(const Problem& problem, Result& result, double tolerance) {
  return polish_with(problem, result, tolerance, kAfterSolve);
}

bool polish_guess(const Problem& problem, Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<const Eigen::VectorXd> y,
                  Eigen::Ref<const Eigen::VectorXd> z, Result& result, double tolerance) {
  if (x.size() != problem.num_variables() || z.size() != problem.num_variables() ||
      y.size() != problem.num_constraints()) {
    return false;
  }
  const auto start = std::chrono::steady_clock::now();
  Result guess;
  guess.status = Status::Optimal;
  guess.x = x;
  guess.y = y;
  guess.z = z;
  // Zero residuals "before": the polished point must meet `tolerance` itself.
  if (!polish_with(problem, guess, tolerance, kFromGuess)) return false;
  guess.iterations = 0;
  guess.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result = std::move(guess);
  return true;
}

}  // namespace oba::qp
