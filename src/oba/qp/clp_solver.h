// The reference backend: COIN-OR Clp 1.17 with its quadratic objective.
//
// It is here to check oba's own solver against an independent, mature code
// (tests and benchmarks), not to run the simulation: its QP simplex is exact
// at a vertex of the active set but slow on large problems, and its barrier is
// fast but stops short of 1e-9 on hard problems (see docs/qp.md).
#pragma once

#include "oba/qp/solver.h"

namespace oba::qp {

class ClpSolver final : public Solver {
 public:
  enum class Algorithm {
    PrimalSimplex,  ///< Clp's QP primal simplex (ClpSimplex::primal on a quadratic objective)
    Barrier,        ///< Clp's primal-dual barrier (ClpInterior with its KKT Cholesky), no crossover
  };

  explicit ClpSolver(Algorithm algorithm = Algorithm::PrimalSimplex) : algorithm_(algorithm) {}

  std::string_view name() const override { return "clp"; }
  Result solve(const Problem& problem) override;
  /// Ignored: a fresh Clp model is built for every solve.
  void set_warm_start(const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&) override {}

 private:
  Algorithm algorithm_;
};

}  // namespace oba::qp
