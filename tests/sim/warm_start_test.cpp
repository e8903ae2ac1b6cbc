// Warm starts (issue #18): the first QP of each stage in a frame tried from
// the last frame's multipliers (sim/pair_warm_start.h,
// sim/contact_warm_start.h), and a position QP the solver leaves unsolved.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "oba/collision/close_pairs.h"
#include "oba/qp/problem_builder.h"
#include "oba/sim/position_update.h"
#include "oba/sim/frame_loop.h"
#include "oba/sim/stage_qp.h"
#include "test_world.h"

namespace oba {
namespace {

// Three cubes dropped a little apart onto a static floor, turned a little,
// so that they land, slide and settle; awake throughout (no sleeping), so
// that the frames at rest still solve their QPs.
World three_cubes(bool warm) {
  World w = test::empty_world();
  const int floor = test::add_box(w, Vec3(3, 3, 0.5), Vec3(0, 0, -0.5));
  w.bodies[floor].kind = BodyKind::kStatic;
  w.assign_mass(w.bodies[floor]);
  for (int i = 0; i < 3; ++i) {
    const Quat q(Eigen::AngleAxisd(0.05 * (i - 1), Vec3(1, 2, 0).normalized()));
    test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.05 * (i - 1), 0.02 * i, 0.55 + 1.1 * i), q);
  }
  w.settings.solver.warm_start_frames = warm;
  w.settings.solver.sleep.enabled = false;
  return w;
}

int guesses_taken(const QpLog& log, QpStage stage, int from_frame) {
  return static_cast<int>(std::count_if(log.records.begin(), log.records.end(), [&](const QpRecord& r) {
    return r.stage == stage && r.frame >= from_frame && r.iterations == 0;
  }));
}

TEST(WarmStart, WarmStartedPileFollowsTheColdOneAndRestsOnGuesses) {
  World warm = three_cubes(true), cold = three_cubes(false);
  FrameLoop warm_sim(warm), cold_sim(cold);
  QpLog log;
  warm_sim.set_qp_log(&log);
  constexpr int kFrames = 120;
  for (int f = 1; f <= kFrames; ++f) {
    warm_sim.step();
    cold_sim.step();
    ASSERT_TRUE(collision::find_overlaps(warm, 1e-6).empty()) << "frame " << f;
    for (size_t i = 0; i < warm.bodies.size(); ++i) {
      // Both solve every QP to its tolerances; the paths may part by what those leave.
      ASSERT_LT((warm.bodies[i].x - cold.bodies[i].x).norm(), 1e-6) << "body " << i << ", frame " << f;
      ASSERT_LT(warm.bodies[i].q.angularDistance(cold.bodies[i].q), 1e-6) << "body " << i << ", frame " << f;
    }
  }
  // At rest (the last 40 frames) each stage's first QP of a frame is the last frame's answer, checked.
  const int rest = kFrames - 39;
  for (QpStage stage : {QpStage::kPosition, QpStage::kMomentum, QpStage::kAcceleration})
    EXPECT_GE(guesses_taken(log, stage, rest), 40) << stage_name(stage);
  const int cold_qps = static_cast<int>(std::count_if(log.records.begin(), log.records.end(), [&](const QpRecord& r) {
    return r.frame >= rest && r.iterations > 0;
  }));
  EXPECT_EQ(cold_qps, 0);
}

// min ½ Σ (x_i − t_i)² subject to x_i ≤ 1: the bounds of the coordinates with
// t_i > 1 are active.
qp::Problem clipped_projection(const Eigen::VectorXd& t) {
  qp::ProblemBuilder b;
  for (int i = 0; i < t.size(); ++i) {
    b.add_variable();
    b.add_quadratic(i, i, 1.0);
    b.add_linear(i, -t[i]);
    const int row = b.add_row(-qp::kInfinity, 1.0);
    b.add_coefficient(row, i, 1.0);
  }
  qp::Problem p;
  b.build(p);
  return p;
}

TEST(WarmStart, WrongGuessIsNeverTaken) {
  Eigen::VectorXd t(4);
  t << 2.0, 0.5, 3.0, -1.0;
  const qp::Problem p = clipped_projection(t);
  std::unique_ptr<qp::Solver> solver = qp::make_solver(qp::Backend::Oba, stage_qp_settings());
  std::unique_ptr<qp::Solver> fallback;
  qp::Result cold;
  solve_stage_qp(*solver, fallback, nullptr, p, StageQpOptions{}, cold);
  ASSERT_EQ(cold.status, qp::Status::Optimal);
  // The guess holds the wrong rows: those of coordinates 1 and 3, which the
  // optimum leaves slack, and a point far from the optimum.
  const Eigen::VectorXd gx = Eigen::VectorXd::Constant(4, 5.0);
  Eigen::VectorXd gy = Eigen::VectorXd::Zero(4);
  gy[1] = -7.0;  // a row x ≤ 1 pushes with y ≤ 0
  gy[3] = -7.0;
  const Eigen::VectorXd gz = Eigen::VectorXd::Zero(4);
  StageQpOptions options;
  options.guess_x = &gx;
  options.guess_y = &gy;
  options.guess_z = &gz;
  qp::Result warm;
  solve_stage_qp(*solver, fallback, nullptr, p, options, warm);
  ASSERT_EQ(warm.status, qp::Status::Optimal);
  const Eigen::Vector4d optimum(1.0, 0.5, 1.0, -1.0);
  EXPECT_LT((warm.x - optimum).norm(), 1e-9);
  EXPECT_LT((warm.x - cold.x).norm(), 1e-9);
}

// The same in the position update: a frame that pressed two boxes together
// leaves multipliers that the next frame, which pulls them apart, must not use.
TEST(WarmStart, StaleMultipliersOfTheLastFrameAreNotTaken) {
  auto boxes = [] {
    World w = test::empty_world(Vec3::Zero());
    test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(-0.6, 0, 0));
    test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.6, 0, 0));
    return w;
  };
  auto targets = [](const World& w, double x) {
    PositionTargets t;
    for (const Body& b : w.bodies) t.pose.push_back(b.pose());
    t.pose[0].position.x() = -x;
    t.pose[1].position.x() = x;
    return t;
  };
  World warm = boxes(), cold = boxes();
  PositionUpdate warm_update(qp::Backend::Oba), cold_update(qp::Backend::Oba);
  warm_update.run(warm, targets(warm, 0.0));  // pressed: both rows carry load
  cold_update.run(cold, targets(cold, 0.0));
  cold_update.reset_caches();
  // Apart, yet close enough to stay a close pair: the remembered rows are slack now.
  QpLog log;
  warm_update.set_log(&log);
  warm_update.run(warm, targets(warm, 0.505));
  cold_update.run(cold, targets(cold, 0.505));
  for (size_t i = 0; i < warm.bodies.size(); ++i) {
    EXPECT_NEAR(warm.bodies[i].x.x(), (i == 0 ? -0.505 : 0.505), 1e-9);
    EXPECT_LT((warm.bodies[i].x - cold.bodies[i].x).norm(), 1e-9);
  }
}

// A solver that leaves its n-th solve unsolved, with an iterate or none. The
// iterate is half the optimal step (feasible: x = 0 is, and the rows are
// convex) without multipliers, so that polishing cannot rescue it.
class UnsolvedSolver : public qp::Solver {
 public:
  UnsolvedSolver(int unsolved_on, qp::Status status, bool with_iterate)
      : unsolved_on_(unsolved_on), status_(status), with_iterate_(with_iterate),
        inner_(qp::make_solver(qp::Backend::Oba, stage_qp_settings())) {}
  std::string_view name() const override { return "unsolved"; }
  void solve(const qp::Problem& p, qp::Result& result) override {
    const bool unsolved = ++calls_ == unsolved_on_ || unsolved_on_ == 0;
    if (!unsolved) {
      inner_->solve(p, result);
      return;
    }
    qp::Result r;
    if (with_iterate_) {
      r.x = 0.5 * inner_->solve(p).x;
      r.y = Eigen::VectorXd::Zero(p.num_constraints());
      r.z = Eigen::VectorXd::Zero(p.num_variables());
      r.residuals = qp::compute_residuals(p, r.x, r.y, r.z);
    }
    r.status = status_;
    result = std::move(r);
  }
  void set_warm_start(Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<const Eigen::VectorXd>,
                      Eigen::Ref<const Eigen::VectorXd>) override {}

 private:
  int unsolved_on_;  // 0: every solve
  qp::Status status_;
  bool with_iterate_;
  int calls_ = 0;
  std::unique_ptr<qp::Solver> inner_;
};

struct SideBySide {
  World w = test::empty_world(Vec3::Zero());
  PositionTargets t;
  SideBySide() {
    test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(-0.6, 0, 0));
    test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.6, 0, 0));
    for (const Body& b : w.bodies) t.pose.push_back(b.pose());
    // Each wants the other's place: the QP presses them together.
    t.pose[0].position = Vec3(-0.1, 0, 0);
    t.pose[1].position = Vec3(0.1, 0, 0);
    w.settings.solver.active_set_guess = false;
  }
};

TEST(WarmStart, IterationLimitWithAFeasibleIterateIsAStepNotARollback) {
  SideBySide s;
  // The first QP stops at the iteration limit, at the optimum's iterate.
  PositionUpdate update(std::make_unique<UnsolvedSolver>(1, qp::Status::IterationLimit, true),
                        std::make_unique<UnsolvedSolver>(0, qp::Status::IterationLimit, false));
  const PositionUpdateStats stats = update.run(s.w, s.t);
  EXPECT_FALSE(stats.elastic);
  EXPECT_EQ(stats.rollbacks, 0);
  EXPECT_GE(stats.warnings, 1);
  EXPECT_NEAR(s.w.bodies[0].x.x(), -0.5, 1e-6);
  EXPECT_NEAR(s.w.bodies[1].x.x(), 0.5, 1e-6);
  EXPECT_LE(stats.max_overlap, 1e-6);
}

TEST(WarmStart, UnsolvedQpWithoutAnIterateStopsWhereItIsNotElastic) {
  for (qp::Status status : {qp::Status::IterationLimit, qp::Status::NumericalFailure}) {
    SideBySide s;
    // Every QP fails, the fallback's too, and no iterate comes back.
    PositionUpdate update(std::make_unique<UnsolvedSolver>(0, status, false),
                          std::make_unique<UnsolvedSolver>(0, status, false));
    const PositionUpdateStats stats = update.run(s.w, s.t);
    EXPECT_FALSE(stats.elastic) << qp::to_string(status);
    EXPECT_EQ(stats.rollbacks, 0);
    EXPECT_GE(stats.warnings, 1);
    // The frame's start: feasible, as the loop found it.
    EXPECT_NEAR(s.w.bodies[0].x.x(), -0.6, 1e-12);
    EXPECT_NEAR(s.w.bodies[1].x.x(), 0.6, 1e-12);
  }
}

}  // namespace
}  // namespace oba
