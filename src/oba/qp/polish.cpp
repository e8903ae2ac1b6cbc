#include "oba/qp/polish.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <vector>

#include "oba/qp/kkt_system.h"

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
// The weight E of an inactive constraint's row: large enough that the row
// takes no part (the interior-point method's own cap on E, for the same reason).
constexpr double kInactive = 1e20;
// The polish factors only the active constraints' rows when they are fewer
// than 1 / kActiveShare of all constraints.
constexpr int kActiveShare = 4;

// An active constraint: a row of A (index < m) or a variable bound (m + j),
// held at `value`.
struct Active {
  int index;
  double value;
  bool lower;  // at its lower bound (dual ≥ 0) or its upper one (dual ≤ 0)
  bool equality;
};

// The polish's storage, kept by each thread from one polish to the next: the
// active set, the matrix C of the problem's constraints and the KKT systems
// of the last few patterns of C, each with its symbolic analysis (AMD order,
// elimination tree). Every constraint has its row in C whether or not it is
// active, so that the analysis depends on the problem's pattern alone: it
// serves every round of a polish, the polish of a guess and of the solve
// that follows it, and the next QPs of the same pattern (on the Stack, 554
// analyses in 140 frames where one per active set made 2,068). All storage
// is grown, never shrunk.
class Polisher {
 public:
  bool polish(const Problem& p, Eigen::Ref<const Eigen::VectorXd> x0, Eigen::Ref<const Eigen::VectorXd> y0,
              Eigen::Ref<const Eigen::VectorXd> z0, const Residuals& before, double tolerance, const Effort& effort,
              Result& result);

 private:
  void classify(int index, double value, double lo, double hi, double dual);
  void add_violated(int index, double value, double lo, double hi, double tolerance);
  void build_constraints(const Problem& p, bool active_only);
  int row_of(const Active& a) const;
  bool solve_on_active_set(const Problem& p, KktSystem& kkt, const Effort& effort);

  std::vector<Active> active_, kept_;
  std::vector<char> in_set_;
  // C: A's rows, then a row per variable with a finite bound, or only the
  // active ones of those (row_of_[index], −1 for none); K = [P + δI, Cᵀ; C, −(E + δI)].
  SparseMatrix c_;
  std::vector<int> row_of_;
  // The KKT systems of the last few problems' patterns, each with its
  // analysis: the stages of a frame take turns on a thread, and a stage's
  // pattern often comes back (the same pairs and contacts next frame).
  KktSystem& system_for(const SparseMatrix& P);
  static constexpr int kKeptAnalyses = 4;
  std::array<KktSystem, kKeptAnalyses> systems_;
  std::array<long, kKeptAnalyses> last_use_{};
  long uses_ = 0;
  Eigen::VectorXd ax_, zero_n_, e_, rhs_x_, rhs_y_, x_, w_, y_, z_;
  ResidualScratch scratch_;
};

void Polisher::classify(int index, double value, double lo, double hi, double dual) {
  if (lo == hi) {
    active_.push_back({index, hi, true, true});
  } else if (std::isfinite(lo) && dual > value - lo) {
    active_.push_back({index, lo, true, false});
  } else if (std::isfinite(hi) && -dual > hi - value) {
    active_.push_back({index, hi, false, false});
  }
}

void Polisher::add_violated(int index, double value, double lo, double hi, double tolerance) {
  if (in_set_[static_cast<size_t>(index)] != 0) return;
  const double slack = tolerance * std::max(1.0, std::abs(value));
  if (value < lo - slack) {
    active_.push_back({index, lo, true, false});
    in_set_[static_cast<size_t>(index)] = 1;
  } else if (value > hi + slack) {
    active_.push_back({index, hi, false, false});
    in_set_[static_cast<size_t>(index)] = 1;
  }
}

void Polisher::build_constraints(const Problem& p, bool active_only) {
  const int n = p.num_variables(), m = p.num_constraints();
  row_of_.resize(static_cast<size_t>(n + m));
  int rows = 0;
  for (int i = 0; i < m; ++i)
    row_of_[static_cast<size_t>(i)] = !active_only || in_set_[static_cast<size_t>(i)] != 0 ? rows++ : -1;
  for (int j = 0; j < n; ++j) {
    const auto k = static_cast<size_t>(m + j);
    const bool kept = active_only ? in_set_[k] != 0 : std::isfinite(p.xl[j]) || std::isfinite(p.xu[j]);
    row_of_[k] = kept ? rows++ : -1;
  }
  c_.reset(rows, n, p.A.nonZeros() + n);
  int* outer = c_.outerIndexPtr();
  int* inner = c_.innerIndexPtr();
  double* value = c_.valuePtr();
  int pos = 0;
  for (int j = 0; j < n; ++j) {
    outer[j] = pos;
    for (SparseMatrix::InnerIterator it(p.A, j); it; ++it) {
      const int r = row_of_[static_cast<size_t>(it.row())];
      if (r < 0) continue;
      inner[pos] = r;
      value[pos++] = it.value();
    }
    const int bound = row_of_[static_cast<size_t>(m + j)];
    if (bound >= 0) {
      inner[pos] = bound;
      value[pos++] = 1.0;
    }
  }
  outer[n] = pos;
  c_.finish();
}

int Polisher::row_of(const Active& a) const { return row_of_[static_cast<size_t>(a.index)]; }

// Solves the equality-constrained QP of active_: the point x_ and, in w_ on
// each active constraint's row of C, its dual with the opposite sign (the
// multipliers w of Px + q + Cᵀw = 0 are minus the duals of
// Px + q − Aᵀy − z = 0). Every constraint keeps its row of C, so that the
// pattern and its analysis stay those of the problem whatever the active
// set: an inactive row gets the weight E = kInactive (its multiplier is
// (Cx)_r / E, a few 1e-20), an active one E = 0.
// Returns false if the factorisation fails or the point is not finite.
bool Polisher::solve_on_active_set(const Problem& p, KktSystem& kkt, const Effort& effort) {
  const int n = p.num_variables();
  const int rows = static_cast<int>(c_.rows());
  auto e = grown_head(e_, rows);
  auto rhs_y = grown_head(rhs_y_, rows);
  e.setConstant(kInactive);
  rhs_y.setZero();
  for (const Active& a : active_) {
    const int r = row_of(a);
    e[r] = 0.0;
    rhs_y[r] = a.value;
  }
  grown_head(zero_n_, n).setZero();
  if (!kkt.factorize(zero_n_.head(n), e, effort.regularisation, effort.regularisation)) return false;
  auto rhs_x = grown_head(rhs_x_, n);
  rhs_x = -p.q;
  kkt.solve(rhs_x, rhs_y, grown_head(x_, n), grown_head(w_, rows), effort.refinement_steps);
  return x_.head(n).allFinite() && w_.head(rows).allFinite();
}

bool Polisher::polish(const Problem& p, Eigen::Ref<const Eigen::VectorXd> x0, Eigen::Ref<const Eigen::VectorXd> y0,
                      Eigen::Ref<const Eigen::VectorXd> z0, const Residuals& before, double tolerance,
                      const Effort& effort, Result& result) {
  const int n = p.num_variables(), m = p.num_constraints();
  auto ax = grown_head(ax_, m);
  ax.noalias() = p.A * x0;

  // Active set: equalities always; an inequality where its dual outweighs its slack.
  active_.clear();
  for (int i = 0; i < m; ++i) classify(i, ax[i], p.l[i], p.u[i], y0[i]);
  for (int j = 0; j < n; ++j) classify(m + j, x0[j], p.xl[j], p.xu[j], z0[j]);

  // The guess can be a little wrong, in two ways, and each round mends
  // both as an active-set method would. Rows that touch in the same plane
  // (a face's vertices against a flat part) are dependent, and the
  // regularised system spreads their force the least-squares way, which can
  // pull on some of them: rows with a dual of the wrong sign are dropped. A
  // row left out that the point then violates is added. Whatever the rounds
  // end with must pass the final checks below.
  in_set_.assign(static_cast<size_t>(n + m), 0);
  for (const Active& a : active_) in_set_[static_cast<size_t>(a.index)] = 1;
  // The whole pattern, unless the active set is a small part of it (a
  // position QP: a few hundred active rows of thousands), where factoring
  // every row would cost more than analysing the active ones each round.
  const bool active_only = static_cast<int>(active_.size()) * kActiveShare < m + n;
  bool settled = false;
  for (int round = 0; round < effort.rounds && !settled; ++round) {
    if (round == 0 || active_only) build_constraints(p, active_only);
    KktSystem& kkt = system_for(p.P);
    if (round == 0 || active_only) kkt.setup(p.P, c_);
    if (!solve_on_active_set(p, kkt, effort)) return false;
    kept_.clear();
    for (const Active& a : active_) {
      const double dual = -w_[row_of(a)];
      if (a.equality || (a.lower ? dual >= -tolerance : dual <= tolerance)) {
        kept_.push_back(a);
      } else {
        in_set_[static_cast<size_t>(a.index)] = 0;
      }
    }
    if (kept_.size() != active_.size()) {
      active_.swap(kept_);
      continue;
    }
    // The last round leaves violated rows to the residual check below.
    if (round + 1 == effort.rounds) {
      settled = true;
      break;
    }
    ax.noalias() = p.A * x_.head(n);
    const size_t before_count = active_.size();
    for (int i = 0; i < m; ++i) add_violated(i, ax[i], p.l[i], p.u[i], tolerance);
    for (int j = 0; j < n; ++j) add_violated(m + j, x_[j], p.xl[j], p.xu[j], tolerance);
    settled = active_.size() == before_count;
  }
  if (!settled) return false;

  auto y = grown_head(y_, m);
  auto z = grown_head(z_, n);
  y.setZero();
  z.setZero();
  for (const Active& a : active_) (a.index < m ? y[a.index] : z[a.index - m]) = -w_[row_of(a)];
  const auto x = x_.head(n);
  const Residuals polished = compute_residuals(p, x, y, z, scratch_);
  if (polished.primal_relative > std::max(tolerance, before.primal_relative) ||
      polished.dual_relative > std::max(tolerance, before.dual_relative)) {
    return false;
  }
  result.x = x;
  result.y = y;
  result.z = z;
  result.residuals = polished;
  result.objective = polished.primal_objective;  // ½xᵀPx + qᵀx + r, as Problem::objective
  return true;
}

KktSystem& Polisher::system_for(const SparseMatrix& P) {
  // c_ holds this problem's constraints already.
  int chosen = 0;
  for (int s = 0; s < kKeptAnalyses; ++s) {
    if (systems_[static_cast<size_t>(s)].analysed_for(P, c_)) {
      chosen = s;
      break;
    }
    if (last_use_[static_cast<size_t>(s)] < last_use_[static_cast<size_t>(chosen)]) chosen = s;
  }
  last_use_[static_cast<size_t>(chosen)] = ++uses_;
  return systems_[static_cast<size_t>(chosen)];
}

// One polisher per thread: the stages' workers each keep theirs warm.
Polisher& thread_polisher() {
  thread_local Polisher polisher;
  return polisher;
}

}  // namespace

bool polish(const Problem& problem, Result& result, double tolerance) {
  if (result.status != Status::Optimal || result.x.size() != problem.num_variables()) return false;
  return thread_polisher().polish(problem, result.x, result.y, result.z, result.residuals, tolerance, kAfterSolve,
                                  result);
}

bool polish_guess(const Problem& problem, Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<const Eigen::VectorXd> y,
                  Eigen::Ref<const Eigen::VectorXd> z, Result& result, double tolerance) {
  if (x.size() != problem.num_variables() || z.size() != problem.num_variables() ||
      y.size() != problem.num_constraints()) {
    return false;
  }
  const auto start = std::chrono::steady_clock::now();
  // Zero residuals "before": the polished point must meet `tolerance` itself.
  if (!thread_polisher().polish(problem, x, y, z, Residuals{}, tolerance, kFromGuess, result)) return false;
  result.status = Status::Optimal;
  result.iterations = 0;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

}  // namespace oba::qp
