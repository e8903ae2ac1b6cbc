// Settings::stall_iterations: a solve whose tolerances lie below what
// rounding lets the iterates reach stops once it has stopped progressing,
// not at the iteration cap, and its point is the converged one.
#include "oba/qp/interior_point_solver.h"

#include "synthetic_position_update.h"

#include <gtest/gtest.h>

namespace oba::qp {
namespace {

TEST(Stall, UnreachableGapStopsEarlyAtTheConvergedPoint) {
  testing::SyntheticOptions o;
  o.bodies = 30;
  o.pairs = 50;
  const testing::SyntheticProblem p = testing::make_position_update_qp(o);

  InteriorPointSolver reference;
  const Result converged = reference.solve(p.problem);
  ASSERT_EQ(converged.status, Status::Optimal);

  InteriorPointSolver solver;
  solver.settings.eps_gap = 1e-30;  // below rounding: only the stall rule can stop it
  solver.settings.stall_iterations = 4;
  solver.settings.max_iterations = 100;
  const Result r = solver.solve(p.problem);
  EXPECT_EQ(r.status, Status::IterationLimit);
  EXPECT_LT(r.iterations, 50);  // 29 here: the gap improves to rounding level, then stalls
  EXPECT_LE(r.residuals.primal_relative, solver.settings.stall_accuracy);
  EXPECT_LE(r.residuals.dual_relative, solver.settings.stall_accuracy);
  EXPECT_LE(r.residuals.gap_relative, solver.settings.stall_accuracy);
  const int k = p.body_variables;
  EXPECT_LE((r.x.head(k) - converged.x.head(k)).lpNorm<Eigen::Infinity>(), 1e-6);

  // Off by default: the same solve runs to the cap.
  InteriorPointSolver capped;
  capped.settings.eps_gap = 1e-30;
  capped.settings.max_iterations = 40;
  EXPECT_EQ(capped.solve(p.problem).iterations, 40);
}

}  // namespace
}  // namespace oba::qp
