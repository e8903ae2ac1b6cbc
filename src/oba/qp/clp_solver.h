// The reference backend: COIN-OR Clp 1.17 with its quadratic objective.
//
// It is here to check oba's own solver against an independent, mature code
// (tests and benchmarks), not to run the simulation. Clp's answers are not
// taken on trust: an "optimal" answer whose residuals (compute_residuals)
// exceed kClpAcceptance is not accepted. On position-update QPs no single Clp
// method was reliable (docs/qp.md has the figures): the QP primal simplex
// reports "optimal" with dual residuals of order one, the barrier with
// crossover can end far from the optimum (HS21) or abort the process (its
// crossover runs the QP simplex), the barrier alone with Clp's
// default tolerances stops at gaps of 1e-6 to 1e-2. The default, Automatic,
// therefore tries in turn the barrier without crossover at tolerances 1e-10,
// the same without Clp's scaling, and the same after Clp's presolve,
// and keeps the first answer accepted. The QP simplex is left out: on
// degenerate position updates it ran for minutes and, on an infeasible one,
// aborted the process from inside Clp ("dual off to infinity"). Clp's barrier
// rarely proves infeasibility; the tests only ask it not to claim an optimum.
#pragma once

#include "oba/qp/solver.h"

namespace oba::qp {

class ClpSolver final : public Solver {
 public:
  enum class Algorithm {
    Automatic,      ///< the methods below in turn, until one is accepted
    Barrier,        ///< Clp's primal-dual barrier, tolerances 1e-10, no presolve, no crossover
    UnscaledBarrier,   ///< the same without Clp's scaling
    PresolvedBarrier,  ///< Clp's presolve, then the barrier (no crossover), tolerances 1e-10
    PrimalSimplex,  ///< Clp's QP primal simplex (ClpSimplex::primal on a quadratic objective)
  };

  /// Relative primal and dual residual and gap above which Clp's "optimal" is not believed
  /// (the primal residual also relative to the largest finite bound).
  static constexpr double kClpAcceptance = 1e-6;

  explicit ClpSolver(Algorithm algorithm = Algorithm::Automatic) : algorithm_(algorithm) {}

  std::string_view name() const override { return "clp"; }
  using Solver::solve;
  /// Iterations are summed over the methods tried.
  void solve(const Problem& problem, Result& result) override;
  /// Ignored: a fresh Clp model is built for every solve.
  void set_warm_start(Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<const Eigen::VectorXd>,
                      Eigen::Ref<const Eigen::VectorXd>) override {}

 private:
  Result solve_with(const Problem& problem, Algorithm algorithm) const;

  Algorithm algorithm_;
};

}  // namespace oba::qp
