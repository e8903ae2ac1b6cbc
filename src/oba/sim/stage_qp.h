// How the three stages solve their QPs: tight tolerances, polishing, the Clp
// fallback, all through one driver (solve_stage_qp).
#pragma once

#include <algorithm>
#include <memory>

#include "oba/qp/isolated_solver.h"
#include "oba/qp/polish.h"
#include "oba/qp/solver.h"
#include "oba/sim/qp_log.h"

namespace oba {

// The stages need the solution itself, not only its objective, to the
// precision of the geometry: an interior-point solution that stops at a
// duality gap ε leaves an active row slack by about ε / (its multiplier),
// and resting contacts have tiny multipliers, so a body at rest would creep
// by that slack every frame. Hence tolerances far tighter than the QP
// layer's defaults, then polishing. On large position QPs the iterates can
// stall short of such tolerances; the stall rule keeps that cheap, and
// solve_polished accepts a stalled solve that polishing, or the default
// accuracy, vouches for. A stall is recognised after four iterations
// without progress (the gap of a large position QP can sit at 2e-13 from
// iteration 17 to the cap): the iterate is then as good as the cap's, at a
// third of the cost.
inline qp::Settings stage_qp_settings() {
  qp::Settings s;
  s.eps_primal = 1e-12;
  s.eps_dual = 1e-12;
  s.eps_gap = 1e-13;
  // A position QP of a 24-body pile can take 62 iterations to converge;
  // stalls stop long before this.
  s.max_iterations = 100;
  s.stall_iterations = 4;
  return s;
}

// The position update's QPs couple bodies only through pairs: rows of nine
// nonzeros (a body and a pair's plane) and no equalities. Their normal
// equations are small and sparse, and factoring them (qp/normal_equations.h)
// costs about two thirds of the whole KKT matrix's LDLᵀ (docs/qp.md). The
// response stages keep the general path: their momentum and joint rows are
// equalities through every contact of a body, whose cliques would fill N;
// the acceleration QP with (21) substituted, whose N is small, measured
// slower all the same (docs/contact-response.md).
inline qp::Settings position_qp_settings() {
  qp::Settings s = stage_qp_settings();
  s.linear_system = qp::LinearSystem::NormalEquations;
  return s;
}

// The response stages' `stalled_gap`. Their large QPs can stall just short
// of the default accuracy: three of the 200-cube pile of the efficiency
// experiment (momentum QPs of 5,000-6,000 variables, an acceleration QP of
// 4,000) ran to the cap at relative gaps of 1.9e-9 to 3.2e-9 with
// residuals of 1e-12, and went on to Clp, which took minutes and failed.
// A gap of 1e-8 leaves the kinetic energy within 1e-8 of its minimum,
// which the momentum update's energy test and the frame's energy guard
// check anyway.
inline constexpr double kResponseStalledGap = 1e-8;

// Solves and polishes (qp/polish.h): the active rows solved exactly, so that
// resting contacts hold bodies exactly where they are.
//
// `stalled_gap` is the relative duality gap a stalled solve may keep when
// polishing fails (its residuals must still meet the QP layer's default
// accuracy): kResponseStalledGap for the response stages, looser for
// the position update, whose loop solves again from wherever the QP leaves
// it and needs feasibility, not the last digits of optimality (a pile's
// position QP can stall at a gap of 1.4e-8 with exact feasibility).
//
// The answer goes into `result`, whose storage the solve reuses.
inline void solve_polished(qp::Solver& solver, const qp::Problem& problem, qp::Result& result,
                           double stalled_gap = kResponseStalledGap) {
  solver.solve(problem, result);
  if (result.status == qp::Status::IterationLimit) {
    // Stalled near the optimum: take it if polishing confirms it, or if it
    // meets the QP layer's default accuracy.
    const qp::Settings usual;
    const qp::Residuals& r = result.residuals;
    const bool accurate = result.x.size() == problem.num_variables() && r.primal_relative <= usual.eps_primal &&
                          r.dual_relative <= usual.eps_dual &&
                          r.gap_relative <= std::max(usual.eps_gap, stalled_gap);
    result.status = qp::Status::Optimal;
    if (!qp::polish(problem, result) && !accurate) result.status = qp::Status::IterationLimit;
    return;
  }
  qp::polish(problem, result);
}

// Whether a stage's solve gave no usable answer.
inline bool stage_failed(const qp::Result& r) { return r.status != qp::Status::Optimal || !r.x.allFinite(); }

// The reference backend for a response QP the interior-point method could
// not solve: it can stall on a degenerate cone QP (seen at duality gaps of
// 1e-4 to 0.1 after its 100 iterations, on QPs of a few hundred variables,
// in 3 of the 50 long random piles). Made on first need.
// Clp's barrier is slow and unreliable on large QPs. On the response QPs of
// 2,700-6,000 variables that reached it (the 200-cube shaft, the Robot) it
// took 90-390 s a QP despite its time limit, the Robot's run spent over 50
// minutes in it at one frame, and it failed them or aborted the process
// (docs/qp.md). A larger QP that the interior-point method
// fails is therefore left failed: the stage counts a warning and falls back
// on its weaker rule.
inline constexpr int kFallbackMaxVariables = 2000;
inline bool fallback_worthwhile(const qp::Problem& p) { return p.num_variables() <= kFallbackMaxVariables; }

// Clp runs in a child process (qp/isolated_solver.h), so that an abort
// inside it fails the one QP instead of ending the run, and a child still
// running after kFallbackWallSeconds is stopped. The limit is there for the
// hangs (Clp's own limit of 60 s per method did not stop them). It is twice
// that limit, not the three times that ClpSolver's Automatic mode could use
// across its three methods: a result depends on the machine's speed only
// for a QP that keeps Clp busy for two minutes (the long random piles whose
// QPs Clp rescues all pass with this limit).
inline constexpr double kFallbackWallSeconds = 120.0;

inline qp::Solver& fallback_solver(std::unique_ptr<qp::Solver>& fallback) {
  if (fallback == nullptr)
    fallback = std::make_unique<qp::IsolatedSolver>(qp::make_solver(qp::Backend::Clp, stage_qp_settings()),
                                                    kFallbackWallSeconds);
  return *fallback;
}

// Whether a stage QP's answer is its guess's (polish_guess reports no
// interior-point iterations; a solve has at least one).
inline bool guess_taken(const qp::Result& r) { return r.status == qp::Status::Optimal && r.iterations == 0; }

// How often a stage tries its guess from the last frame. While a pile
// moves, the last frame's active set is rarely this frame's, and each
// failed guess costs its factorisations: after a failure the stage skips
// the next 1, 3, 7, then 15 frames' guesses; a guess taken resets the wait.
// A pile at rest takes its guess every frame.
class GuessBackoff {
 public:
  bool should_try() {
    if (wait_ == 0) return true;
    --wait_;
    return false;
  }
  void record(bool taken) {
    streak_ = taken ? 0 : std::min(2 * streak_ + 1, kLongestWait);
    wait_ = streak_;
  }
  void reset() { streak_ = wait_ = 0; }

 private:
  static constexpr int kLongestWait = 15;
  int streak_ = 0, wait_ = 0;
};

// How one stage QP goes through the chain of solve_stage_qp.
struct StageQpOptions {
  QpStage stage = QpStage::kPosition;
  int pairs = 0;  // close pairs or contacts, for the log
  double stalled_gap = kResponseStalledGap;
  // A warm start for the first solve (null: none). A failed warm
  // solve is solved again cold: a warm start can leave the interior-point
  // method too close to the boundary to recover, and the cold start is the
  // reference.
  const qp::Vector* warm_x = nullptr;
  const qp::Vector* warm_y = nullptr;
  const qp::Vector* warm_z = nullptr;
  // A guess of the optimum (x, y, z; null: none), tried before any solve by
  // qp::polish_guess, which takes it only when the active set it names
  // gives a point that meets every constraint and dual sign exactly (then
  // the QP costs a few factorisations; the log shows it with 0 iterations).
  // A wrong guess costs those factorisations and changes nothing. The
  // guess is the heads of these vectors (they may be grown buffers,
  // qp::grown_head).
  const Eigen::VectorXd* guess_x = nullptr;
  const Eigen::VectorXd* guess_y = nullptr;
  const Eigen::VectorXd* guess_z = nullptr;
  // Whether a proven infeasibility is the answer (the position update rolls
  // back on it) rather than a failure for Clp to retry.
  bool infeasibility_is_final = false;
};

// The one driver of every stage QP: the guess if it checks out, else
// solve_polished by `solver` (warm, then cold if that fails), then, if the QP is still unsolved and small enough
// (fallback_worthwhile), by the reference backend made in `fallback` on
// first need. Each solve is logged to `log` (when set) and counted: the
// return value is the number of QPs solved, which the stage adds to the
// frame statistics. `result` is the last solve's, except that a fallback
// that fails without proving infeasibility leaves the solver's; its
// storage is reused, so a stage that keeps its Result from QP to QP stops
// allocating for it once it has met the largest.
int solve_stage_qp(qp::Solver& solver, std::unique_ptr<qp::Solver>& fallback, QpLog* log,
                   const qp::Problem& problem, const StageQpOptions& options, qp::Result& result);

}  // namespace oba
