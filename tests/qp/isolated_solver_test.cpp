// A backend in a child process: its answers are the backend's own, and its
// crashes, hangs and exceptions reach the caller as a failed solve or an
// exception, never as the end of the caller's process.
#include "oba/qp/isolated_solver.h"

#include "oba/qp/clp_solver.h"
#include "oba/qp/interior_point_solver.h"
#include "oba/qp/problem_builder.h"

#include "synthetic_position_update.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <limits>
#include <stdexcept>
#include <thread>

namespace oba::qp {
namespace {

// A backend that does whatever the test asks of it instead of solving.
class ScriptedSolver final : public Solver {
 public:
  explicit ScriptedSolver(std::function<Result(const Problem&)> behaviour) : behaviour_(std::move(behaviour)) {}
  std::string_view name() const override { return "scripted"; }
  void solve(const Problem& problem, Result& result) override { result = behaviour_(problem); }
  void set_warm_start(Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<const Eigen::VectorXd>,
                      Eigen::Ref<const Eigen::VectorXd>) override {}

 private:
  std::function<Result(const Problem&)> behaviour_;
};

IsolatedSolver isolate(std::function<Result(const Problem&)> behaviour, double limit = 30.0) {
  return IsolatedSolver(std::make_unique<ScriptedSolver>(std::move(behaviour)), limit);
}

Problem small_problem() {
  testing::SyntheticOptions o;
  o.bodies = 10;
  o.pairs = 20;
  o.seed = 7;
  return testing::make_position_update_qp(o).problem;
}

void expect_failed(const Result& r, const Problem& p, Status status) {
  EXPECT_EQ(r.status, status) << to_string(r.status);
  ASSERT_EQ(r.x.size(), p.num_variables());
  ASSERT_EQ(r.y.size(), p.num_constraints());
  EXPECT_TRUE(r.x.isZero(0.0));
  EXPECT_TRUE(r.y.isZero(0.0));
}

TEST(IsolatedSolver, GivesTheWrappedBackendsAnswerBitForBit) {
  const Problem p = small_problem();
  const Result direct = InteriorPointSolver().solve(p);
  IsolatedSolver isolated(std::make_unique<InteriorPointSolver>(), 30.0);
  const Result r = isolated.solve(p);
  ASSERT_EQ(direct.status, Status::Optimal);
  EXPECT_EQ(r.status, direct.status);
  EXPECT_EQ(r.iterations, direct.iterations);
  EXPECT_EQ(r.objective, direct.objective);
  EXPECT_EQ(r.residuals.gap_relative, direct.residuals.gap_relative);
  EXPECT_EQ(r.x, direct.x);
  EXPECT_EQ(r.y, direct.y);
  EXPECT_EQ(r.z, direct.z);
  EXPECT_GT(r.seconds, 0.0);
}

TEST(IsolatedSolver, PassesItsSettingsOn) {
  const Problem p = small_problem();
  IsolatedSolver isolated(std::make_unique<InteriorPointSolver>(), 30.0);
  isolated.settings.max_iterations = 2;
  EXPECT_EQ(isolated.solve(p).status, Status::IterationLimit);
}

TEST(IsolatedSolver, ABackendThatAbortsIsAFailedSolve) {
  const Problem p = small_problem();
  IsolatedSolver isolated = isolate([](const Problem&) -> Result { std::abort(); });
  expect_failed(isolated.solve(p), p, Status::NumericalFailure);
  // The caller's process goes on and can solve again.
  IsolatedSolver working(std::make_unique<InteriorPointSolver>(), 30.0);
  EXPECT_EQ(working.solve(p).status, Status::Optimal);
}

TEST(IsolatedSolver, ABackendThatHangsIsStoppedAtTheLimit) {
  const Problem p = small_problem();
  IsolatedSolver isolated = isolate(
      [](const Problem&) -> Result {
        std::this_thread::sleep_for(std::chrono::seconds(120));
        return {};
      },
      0.5);
  const auto start = std::chrono::steady_clock::now();
  const Result r = isolated.solve(p);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  expect_failed(r, p, Status::IterationLimit);
  EXPECT_GE(elapsed, 0.5);
  EXPECT_LT(elapsed, 60.0);
}

TEST(IsolatedSolver, AnAnswerOfTheWrongSizeIsAFailedSolve) {
  const Problem p = small_problem();
  IsolatedSolver isolated = isolate([](const Problem&) {
    Result r;
    r.status = Status::Optimal;
    r.x = Eigen::VectorXd::Ones(3);
    return r;
  });
  expect_failed(isolated.solve(p), p, Status::NumericalFailure);
}

TEST(IsolatedSolver, ExceptionsInTheChildAreThrownAgain) {
  const Problem p = small_problem();
  IsolatedSolver invalid = isolate([](const Problem&) -> Result { throw std::invalid_argument("row 3 is NaN"); });
  try {
    invalid.solve(p);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "row 3 is NaN");
  }
  IsolatedSolver other = isolate([](const Problem&) -> Result { throw std::length_error("too long"); });
  EXPECT_THROW(other.solve(p), std::runtime_error);
}

TEST(IsolatedSolver, AMalformedProblemThrowsBeforeAnyChildRuns) {
  Problem p = small_problem();
  p.q[0] = std::numeric_limits<double>::quiet_NaN();
  IsolatedSolver isolated = isolate([](const Problem&) -> Result { std::abort(); });
  EXPECT_THROW(isolated.solve(p), std::invalid_argument);
}

TEST(IsolatedSolver, RefusesNoBackendAndNoTime) {
  EXPECT_THROW(IsolatedSolver(nullptr, 1.0), std::invalid_argument);
  EXPECT_THROW(IsolatedSolver(std::make_unique<InteriorPointSolver>(), 0.0), std::invalid_argument);
}

// Clp 1.17 ends the process on some infeasible position updates ("dual off
// to infinity", backends_test.cpp): seed 207 of backends_test's infeasible
// ones, where it takes 0.02 s; seed 203 it fails in 0.2 s. Isolated, it
// gives a failed solve and never claims an optimum.
TEST(IsolatedSolver, ClpOnInfeasiblePositionUpdatesDoesNotEndTheProcess) {
  for (std::uint64_t seed : {3, 7}) {
    testing::SyntheticOptions o;
    o.bodies = 12;
    o.pairs = 20;
    o.seed = 200 + seed;
    o.contradictions = 1 + static_cast<int>(seed % 3);
    const Problem p = testing::make_position_update_qp(o).problem;
    IsolatedSolver clp(std::make_unique<ClpSolver>(), 60.0);
    const Result r = clp.solve(p);
    EXPECT_NE(r.status, Status::Optimal) << "seed " << o.seed;
    EXPECT_EQ(r.x.size(), p.num_variables());
  }
}

}  // namespace
}  // namespace oba::qp
