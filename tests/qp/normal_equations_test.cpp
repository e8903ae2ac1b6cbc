// The normal-equations path (LinearSystem::NormalEquations, used by the
// position update) gives the general path's answer: on 300 random
// position-update QPs of the paper's structure (bodies on a grid, close
// pairs with their plane variables, critical vertices' rows), a fifth of
// them made infeasible by a contradicting row, the feasible ones reach the
// same objective, body variables and (where unique) multipliers to 1e-9 on
// both paths, and every infeasible one is proven infeasible by its
// certificate on the normal-equations path. (The general path, at the
// stages' tolerances and stall rule, proves 43 of the 60 and stops at the
// iteration limit on 17: not a requirement of its own here.)
#include "oba/qp/interior_point_solver.h"
#include "oba/qp/normal_equations.h"
#include "oba/qp/polish.h"
#include "synthetic_position_update.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace oba::qp {
namespace {

// The stages' tolerances (sim/stage_qp.h), which the QP layer cannot include.
Settings stage_like(LinearSystem form) {
  Settings s;
  s.eps_primal = 1e-12;
  s.eps_dual = 1e-12;
  s.eps_gap = 1e-13;
  s.max_iterations = 100;
  s.stall_iterations = 4;
  s.linear_system = form;
  return s;
}

Result solve_and_polish(InteriorPointSolver& solver, const Problem& problem) {
  Result r = solver.solve(problem);
  polish(problem, r);
  return r;
}

double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max({1.0, a.lpNorm<Eigen::Infinity>(), b.lpNorm<Eigen::Infinity>()});
}

TEST(NormalEquations, SameAnswerAsTheGeneralPathOnRandomPositionQps) {
  InteriorPointSolver general, normal;
  general.settings = stage_like(LinearSystem::QuasiDefinite);
  normal.settings = stage_like(LinearSystem::NormalEquations);
  int infeasible = 0, optimal = 0;
  for (int seed = 1; seed <= 300; ++seed) {
    testing::SyntheticOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.bodies = 2 + seed % 11;
    o.pairs = o.bodies + seed % 7;
    o.vertices_per_side = 1 + seed % 4;
    o.target_scale = 0.5 + 0.25 * (seed % 5);
    o.contradictions = seed % 5 == 0 ? 1 : 0;
    const testing::SyntheticProblem synthetic = testing::make_position_update_qp(o);
    const Problem& problem = synthetic.problem;
    const int bodies = synthetic.body_variables;
    const Result a = solve_and_polish(general, problem);
    const Result b = solve_and_polish(normal, problem);
    if (o.contradictions > 0) {
      EXPECT_EQ(b.status, Status::PrimalInfeasible) << "seed " << seed;
      infeasible += b.status == Status::PrimalInfeasible;
      continue;
    }
    ASSERT_EQ(a.status, Status::Optimal) << "seed " << seed;
    ASSERT_EQ(b.status, Status::Optimal) << "seed " << seed;
    ++optimal;
    EXPECT_LE(std::abs(a.objective - b.objective), 1e-9 * std::max(1.0, std::abs(a.objective))) << "seed " << seed;
    EXPECT_LE(relative_difference(a.x.head(bodies), b.x.head(bodies)), 1e-9) << "seed " << seed;
    // The multipliers are unique when no body rests on more than three
    // coplanar vertices of one pair; four (a face) share their force in
    // infinitely many ways, and each path must only give a valid share.
    if (o.vertices_per_side <= 3) {
      EXPECT_LE(relative_difference(a.y, b.y), 1e-9) << "seed " << seed;
      EXPECT_LE(relative_difference(a.z, b.z), 1e-9) << "seed " << seed;
    }
    EXPECT_LE(b.residuals.dual_relative, 1e-12) << "seed " << seed;
    EXPECT_LE(b.residuals.primal_relative, 1e-12) << "seed " << seed;
  }
  EXPECT_EQ(infeasible, 60);
  EXPECT_EQ(optimal, 240);
}

// A pile of 216 bodies on a cubic grid, each touching its neighbours: the
// factor's fronts are wide, so the normal equations take the supernodal
// factorisation (supernodal_cholesky.h), and the answer is still the
// general path's; a small pile stays simplicial.
TEST(NormalEquations, ALargePileTakesTheSupernodalFactorAndTheGeneralPathsAnswer) {
  testing::SyntheticOptions o;
  o.seed = 3;
  o.bodies = 216;
  o.pairs = 560;
  o.vertices_per_side = 2;
  const testing::SyntheticProblem synthetic = testing::make_position_update_qp(o);
  const Problem& problem = synthetic.problem;
  NormalEquations large;
  large.setup(problem.P, problem.A, false);
  EXPECT_TRUE(large.supernodal());

  testing::SyntheticOptions small_options;
  small_options.bodies = 8;
  small_options.pairs = 12;
  const testing::SyntheticProblem small = testing::make_position_update_qp(small_options);
  NormalEquations simplicial;
  simplicial.setup(small.problem.P, small.problem.A, false);
  EXPECT_FALSE(simplicial.supernodal());

  // The general path at its default tolerances (at the stages' 1e-12 it
  // stalls on a problem this large); the normal equations at the stages'.
  InteriorPointSolver general, normal;
  normal.settings = stage_like(LinearSystem::NormalEquations);
  const Result a = solve_and_polish(general, problem);
  const Result b = solve_and_polish(normal, problem);
  ASSERT_EQ(a.status, Status::Optimal);
  ASSERT_EQ(b.status, Status::Optimal);
  EXPECT_LE(std::abs(a.objective - b.objective), 1e-9 * std::max(1.0, std::abs(a.objective)));
  // The general path's default gap leaves the body variables determined to
  // about its square root; the normal path's own residuals certify it to
  // the stages' 1e-12.
  EXPECT_LE(relative_difference(a.x.head(synthetic.body_variables), b.x.head(synthetic.body_variables)), 1e-4);
  EXPECT_LE(b.residuals.dual_relative, 1e-12);
  EXPECT_LE(b.residuals.primal_relative, 1e-12);
  EXPECT_LE(b.residuals.gap_relative, 1e-12);
}

}  // namespace
}  // namespace oba::qp
