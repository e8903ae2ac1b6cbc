// The two backends against each other on QPs with the position update's
// structure (synthetic_position_update.h): feasible, degenerate (duplicated
// and nearly parallel rows; the plane variables are free with no curvature in
// every case); and oba alone on infeasible ones.
#include "oba/qp/clp_solver.h"
#include "oba/qp/interior_point_solver.h"

#include "synthetic_position_update.h"

#include <gtest/gtest.h>

#include <cmath>

namespace oba::qp {
namespace {

using testing::SyntheticOptions;

// oba's answer must be certified optimal by its own residuals (primal and dual
// feasibility and a gap of 1e-9 prove optimality whatever Clp says). Clp is
// less reliable on these problems (see clp_solver.h), so the answers are
// compared only when Clp's is accepted; when it is not, Clp's point, if
// feasible, must still not beat oba's objective. Returns whether Clp's answer
// was accepted.
bool expect_same_answer(const SyntheticOptions& options) {
  const testing::SyntheticProblem s = testing::make_position_update_qp(options);
  InteriorPointSolver oba;
  ClpSolver clp;
  const Result a = oba.solve(s.problem);
  const Result b = clp.solve(s.problem);
  EXPECT_EQ(a.status, Status::Optimal) << "seed " << options.seed;
  EXPECT_LE(a.residuals.primal_relative, 1e-9) << "seed " << options.seed;
  EXPECT_LE(a.residuals.dual_relative, 1e-9) << "seed " << options.seed;
  EXPECT_LE(a.residuals.gap_relative, 1e-9) << "seed " << options.seed;
  const double tolerance = 1e-6 * std::max(1.0, std::abs(a.objective));
  if (b.status != Status::Optimal) {
    if (b.residuals.primal <= 1e-9) {  // absolute: Clp can end with huge free plane variables
      EXPECT_LE(a.objective, b.objective + tolerance) << "seed " << options.seed;
    }
    return false;
  }
  // Clp is accepted at 1e-6 (ClpSolver::kClpAcceptance): that is the
  // tolerance of the comparison.
  EXPECT_NEAR(a.objective, b.objective, tolerance) << "seed " << options.seed;
  // The objective is strictly convex in the body variables, so they are
  // unique (the plane variables, with no curvature, need not be); a gap g
  // leaves them determined to about √g.
  const int k = s.body_variables;
  EXPECT_LE((a.x.head(k) - b.x.head(k)).lpNorm<Eigen::Infinity>(), 1e-3) << "seed " << options.seed;
  return true;
}

TEST(Backends, AgreeOnFeasiblePositionUpdates) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SyntheticOptions o;
    o.bodies = 8 + static_cast<int>(seed);
    o.pairs = 2 * o.bodies;
    o.seed = seed;
    compared += expect_same_answer(o);
  }
  EXPECT_GE(compared, 6) << "Clp accepted too few answers for the comparison to mean much";
}

TEST(Backends, AgreeOnDegeneratePositionUpdates) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SyntheticOptions o;
    o.bodies = 12;
    o.pairs = 20;
    o.seed = 100 + seed;
    o.duplicated_rows = 15;
    o.nearly_parallel_rows = 15;
    compared += expect_same_answer(o);
  }
  EXPECT_GE(compared, 3) << "Clp accepted too few answers for the comparison to mean much";
}

TEST(Backends, InfeasibleProblemsAreReportedInfeasible) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SyntheticOptions o;
    o.bodies = 12;
    o.pairs = 20;
    o.seed = 200 + seed;
    o.contradictions = 1 + static_cast<int>(seed % 3);
    const Problem p = testing::make_position_update_qp(o).problem;
    // oba only: Clp 1.17 aborts the process on these ("dual off to infinity",
    // from the clean-up simplex after its barrier), see clp_solver.h.
    InteriorPointSolver oba;
    const Result a = oba.solve(p);
    EXPECT_EQ(a.status, Status::PrimalInfeasible) << "seed " << o.seed << ": " << to_string(a.status);
    EXPECT_LT(a.iterations, 60) << "seed " << o.seed;
  }
}

}  // namespace
}  // namespace oba::qp
