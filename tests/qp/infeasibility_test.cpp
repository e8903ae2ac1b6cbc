// Small problems whose answer is a status, not a point: the position update's
// rollback (paper Table 1) depends on infeasibility being reported as such,
// quickly, and never as an iteration limit.
#include "oba/qp/clp_solver.h"
#include "oba/qp/interior_point_solver.h"
#include "oba/qp/problem_builder.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace oba::qp {
namespace {

Problem two_variables(double row_lower, double row_upper, double x_lower, double x_upper, double cost = 0.0,
                      double curvature = 1.0) {
  ProblemBuilder b;
  const int x = b.add_variable(x_lower, x_upper, cost);
  const int y = b.add_variable(x_lower, x_upper, cost);
  if (curvature != 0.0) {
    b.add_quadratic(x, x, curvature);
    b.add_quadratic(y, y, curvature);
  }
  const int r = b.add_row(row_lower, row_upper);
  b.add_coefficient(r, x, 1.0);
  b.add_coefficient(r, y, 1.0);
  Problem p;
  b.build(p);
  return p;
}

TEST(Infeasibility, RowOutsideTheBoxIsPrimalInfeasible) {
  // x + y ≥ 3 with 0 ≤ x, y ≤ 1.
  const Problem p = two_variables(3.0, kInfinity, 0.0, 1.0);
  InteriorPointSolver oba;
  const Result r = oba.solve(p);
  EXPECT_EQ(r.status, Status::PrimalInfeasible);
  EXPECT_LT(r.iterations, 30);
  EXPECT_NE(ClpSolver().solve(p).status, Status::Optimal);
}

TEST(Infeasibility, ContradictorySingletonRowsAreCaughtBeforeIterating) {
  ProblemBuilder b;
  const int x = b.add_variable();
  b.add_coefficient(b.add_row(1.0, kInfinity), x, 1.0);
  b.add_coefficient(b.add_row(-kInfinity, 0.0), x, 1.0);
  Problem p;
  b.build(p);
  const Result r = InteriorPointSolver().solve(p);
  EXPECT_EQ(r.status, Status::PrimalInfeasible);
  EXPECT_EQ(r.iterations, 0);
}

TEST(Infeasibility, UnboundedLinearObjectiveIsDualInfeasible) {
  // min −x − y with x + y ≥ 0, x, y ≥ 0 and no curvature.
  const Problem p = two_variables(0.0, kInfinity, 0.0, kInfinity, -1.0, 0.0);
  const Result r = InteriorPointSolver().solve(p);
  EXPECT_EQ(r.status, Status::DualInfeasible) << to_string(r.status);
  EXPECT_NE(ClpSolver().solve(p).status, Status::Optimal);
}

TEST(Infeasibility, ZeroCurvatureFreeVariablesAreNotUnbounded) {
  // min x² + ... with a free variable d of no cost and no curvature (a plane offset).
  ProblemBuilder b;
  const int x = b.add_variable();
  const int d = b.add_variable();
  b.add_quadratic(x, x, 2.0);
  b.add_linear(x, -2.0);
  const int r = b.add_row(-kInfinity, 0.0);  // x − d ≤ 0
  b.add_coefficient(r, x, 1.0);
  b.add_coefficient(r, d, -1.0);
  Problem p;
  b.build(p);
  const Result res = InteriorPointSolver().solve(p);
  EXPECT_EQ(res.status, Status::Optimal);
  EXPECT_NEAR(res.x[0], 1.0, 1e-8);
}

TEST(Infeasibility, IterationLimitIsAStatusNotAnError) {
  const Problem p = two_variables(1.0, kInfinity, 0.0, 1.0);
  InteriorPointSolver oba;
  oba.settings.max_iterations = 1;
  const Result r = oba.solve(p);
  EXPECT_EQ(r.status, Status::IterationLimit);
}

TEST(Infeasibility, MalformedProblemsThrow) {
  Problem p = two_variables(1.0, kInfinity, 0.0, 1.0);
  p.u[0] = -5.0;  // lower > upper
  EXPECT_THROW(InteriorPointSolver().solve(p), std::invalid_argument);
  EXPECT_THROW(ClpSolver().solve(p), std::invalid_argument);
  p = two_variables(1.0, kInfinity, 0.0, 1.0);
  p.q.resize(5);
  EXPECT_THROW(InteriorPointSolver().solve(p), std::invalid_argument);
}

}  // namespace
}  // namespace oba::qp
