// Re-solving a slightly changed problem, as the position update does between
// its iterations (paper 3.1.4): the warm-started answer must be the cold one,
// and the solver must re-use its symbolic factorisation.
#include "oba/qp/interior_point_solver.h"

#include "synthetic_position_update.h"

#include <gtest/gtest.h>

namespace oba::qp {
namespace {

TEST(WarmStart, SlightlyChangedProblemGivesTheColdAnswer) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    testing::SyntheticOptions o;
    o.bodies = 30;
    o.pairs = 50;
    o.seed = seed;
    const testing::SyntheticProblem first = testing::make_position_update_qp(o);
    o.target_perturbation = 1e-3;
    const testing::SyntheticProblem second = testing::make_position_update_qp(o);

    InteriorPointSolver warm;
    const Result r1 = warm.solve(first.problem);
    ASSERT_EQ(r1.status, Status::Optimal);
    warm.set_warm_start(r1.x, r1.y, r1.z);
    const Result r2 = warm.solve(second.problem);
    const Result cold = InteriorPointSolver().solve(second.problem);
    ASSERT_EQ(r2.status, Status::Optimal);
    ASSERT_EQ(cold.status, Status::Optimal);
    EXPECT_NEAR(r2.objective, cold.objective, 1e-8 * std::max(1.0, std::abs(cold.objective)));
    const int k = first.body_variables;
    EXPECT_LE((r2.x.head(k) - cold.x.head(k)).lpNorm<Eigen::Infinity>(), 1e-5);
    // Same sparsity pattern: one symbolic analysis for both solves.
    EXPECT_EQ(warm.symbolic_analyses(), 1);
  }
}

}  // namespace
}  // namespace oba::qp
