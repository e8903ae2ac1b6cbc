// The position update of section 3.1 on its own: targets given, the bodies
// moved as close to them as non-overlap allows.
#include "oba/sim/position_update.h"

#include <gtest/gtest.h>

#include <random>

#include "oba/collision/close_pairs.h"
#include "oba/sim/frame_loop.h"
#include "oba/sim/position_qp.h"
#include "random_pile.h"
#include "test_world.h"

namespace oba {
namespace {

PositionTargets targets_at_current(const World& w) {
  PositionTargets t;
  for (const Body& b : w.bodies) t.pose.push_back(b.pose());
  return t;
}

// Section 3.1.2's example in 3-D: two unit cubes side by side, each wanting
// the other's place at x = 0. The quadratic objective (5) moves each by half.
TEST(PositionUpdate, TwoBodiesWantingOnePlaceShareTheMoveEqually) {
  World w = test::empty_world(Vec3::Zero());
  const int a = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(-0.6, 0, 0));
  const int b = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.6, 0, 0));
  PositionTargets t = targets_at_current(w);
  t.pose[a].position = Vec3::Zero();
  t.pose[b].position = Vec3::Zero();
  PositionUpdate update(qp::Backend::Oba);
  const PositionUpdateStats stats = update.run(w, t);
  EXPECT_NEAR(w.bodies[a].x.x(), -0.5, 1e-6);
  EXPECT_NEAR(w.bodies[b].x.x(), 0.5, 1e-6);
  EXPECT_NEAR(w.bodies[a].x.y(), 0.0, 1e-6);
  EXPECT_LE(stats.max_overlap, 1e-6);
  EXPECT_FALSE(stats.hit_iteration_cap);
}

// The look-ahead is the pair's, and counts only motion along the normal:
// two balls 5 cm apart (beyond close_distance, 2 cm) falling together by
// 0.3 m, moving 0.3 m apart, or sliding 0.3 m past each other never come
// closer and are no close pair; moving 3 cm towards each other each, they
// are one, and stop touching.
TEST(PositionUpdate, LookAheadCountsOnlyMotionTowardsEachOther) {
  const Shape ball = Shape::build({ConvexPart::make_sphere(Vec3::Zero(), 0.1)}).value();
  struct Motion {
    const char* name;
    Vec3 of_a;  // b moves by the mirror image, −of_a
    bool approaching;
  };
  for (const Motion& m : {Motion{"together", Vec3::Zero(), false}, Motion{"apart", Vec3(-0.3, 0, 0), false},
                          Motion{"sliding past", Vec3(0, 0.3, 0), false}, Motion{"closing", Vec3(0.03, 0, 0), true}}) {
    World w = test::empty_world(Vec3::Zero());
    const int a = test::add_body(w, ball, Vec3(-0.125, 0, 0));
    const int b = test::add_body(w, ball, Vec3(0.125, 0, 0));
    PositionTargets t = targets_at_current(w);
    const Vec3 fall(0, 0, -0.3);
    t.pose[a].position += fall + m.of_a;
    t.pose[b].position += fall - m.of_a;
    PositionUpdate update(qp::Backend::Oba);
    const PositionUpdateStats stats = update.run(w, t);
    EXPECT_EQ(stats.close_pairs, m.approaching ? 1 : 0) << m.name;
    EXPECT_NEAR(w.bodies[a].x.z(), -0.3, 1e-9) << m.name;
    if (m.approaching) {
      EXPECT_NEAR(w.bodies[b].x.x() - w.bodies[a].x.x(), 0.2, 1e-6);
    } else {
      EXPECT_NEAR((w.bodies[a].x - t.pose[a].position).norm(), 0.0, 1e-12) << m.name;
      EXPECT_NEAR((w.bodies[b].x - t.pose[b].position).norm(), 0.0, 1e-12) << m.name;
    }
    EXPECT_LE(stats.max_overlap, 1e-6);
  }
}

// A ball pressed deep into a fixed ball, its target 9 cm inside the contact
// of two 10 cm balls and off the centres' line: the optimum is the target
// pushed out radially to the centres' distance D. Without the curvature of
// the pair in the QP (PositionQp::add_curvature), the iterates creep to it
// by ρ/D = 0.9 a QP; with the bend kept whole, which the fixed ball allows
// (it bends only the moving ball's block), the loop needs a few QPs (23
// when such pairs were counted like pairs of two moving bodies).
TEST(PositionUpdate, BallPressedDeepIntoAFixedBallConvergesInAFewQps) {
  const Shape ball = Shape::build({ConvexPart::make_sphere(Vec3::Zero(), 0.05)}).value();
  World w = test::empty_world(Vec3::Zero());
  const int under = test::add_body(w, ball, Vec3::Zero());
  w.bodies[static_cast<size_t>(under)].kind = BodyKind::kStatic;
  const int top = test::add_body(w, ball, Vec3(0.005, 0.0, 0.1002));
  PositionTargets t = targets_at_current(w);
  t.pose[static_cast<size_t>(top)].position = Vec3(0.005, 0.0, 0.0102);
  PositionUpdate update(qp::Backend::Oba);
  const PositionUpdateStats stats = update.run(w, t);
  const Vec3 target = t.pose[static_cast<size_t>(top)].position;
  const Vec3 optimum = 0.1 * target.normalized();
  EXPECT_NEAR((w.bodies[static_cast<size_t>(top)].x - optimum).norm(), 0.0, 1e-5);
  EXPECT_GE(w.bodies[static_cast<size_t>(top)].x.norm(), 0.1 * (1.0 - 1e-6));
  EXPECT_TRUE(collision::find_overlaps(w, 1e-7).empty());
  EXPECT_FALSE(stats.hit_iteration_cap);
  EXPECT_LE(stats.iterations, 8);
}

// A solver that reports the n-th solve infeasible, then defers to Clp's
// neighbour, the oba backend.
class FailingSolver : public qp::Solver {
 public:
  explicit FailingSolver(int fail_on) : fail_on_(fail_on), inner_(qp::make_solver(qp::Backend::Oba)) {}
  std::string_view name() const override { return "failing"; }
  void solve(const qp::Problem& p, qp::Result& result) override {
    if (++calls_ == fail_on_) {
      result = qp::Result();
      result.status = qp::Status::PrimalInfeasible;
      return;
    }
    inner_->solve(p, result);
  }
  void set_warm_start(Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<const Eigen::VectorXd>,
                      Eigen::Ref<const Eigen::VectorXd>) override {}

 private:
  int fail_on_;
  int calls_ = 0;
  std::unique_ptr<qp::Solver> inner_;
};

// Bodies 0 and 1 both want the origin; the solver reports its second QP
// infeasible. Every QP goes to the solver (no guess), so that the second
// one is the loop's.
PositionUpdateStats press_together_with_a_failing_second_qp(World& w) {
  PositionTargets t = targets_at_current(w);
  t.pose[0].position = Vec3::Zero();
  t.pose[1].position = Vec3::Zero();
  w.settings.solver.active_set_guess = false;
  PositionUpdate update(std::make_unique<FailingSolver>(2));
  return update.run(w, t);
}

TEST(PositionUpdate, InfeasibleQpRollsBackAndStillConverges) {
  World w = test::empty_world(Vec3::Zero());
  const int a = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(-0.6, 0, 0));
  const int b = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.6, 0, 0));
  const PositionUpdateStats stats = press_together_with_a_failing_second_qp(w);
  EXPECT_EQ(stats.rollbacks, 1);
  EXPECT_NEAR(w.bodies[a].x.x(), -0.5, 1e-6);
  EXPECT_NEAR(w.bodies[b].x.x(), 0.5, 1e-6);
}

// An infeasible QP after a step that turned a body is first solved again at
// the same iterate without the turn margins (position_qp.cpp), which only
// make rows stricter: no iterate is rolled back for it.
TEST(PositionUpdate, InfeasibleQpWithTurnMarginsIsSolvedAgainWithoutThem) {
  World w = test::empty_world(Vec3::Zero());
  test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(-0.6, 0, 0));
  test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.75, 0.2, 0), Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ())));
  const PositionUpdateStats stats = press_together_with_a_failing_second_qp(w);
  EXPECT_EQ(stats.rollbacks, 0);
  EXPECT_FALSE(stats.elastic);
  EXPECT_FALSE(stats.hit_iteration_cap);
  EXPECT_TRUE(collision::find_overlaps(w, 1e-6).empty());
}

TEST(PositionUpdate, InfeasibleFirstQpFallsBackToTheElasticForm) {
  World w = test::empty_world(Vec3::Zero());
  const int a = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(-0.6, 0, 0));
  const int b = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.6, 0, 0));
  PositionTargets t = targets_at_current(w);
  t.pose[a].position = Vec3(-0.1, 0, 0);
  t.pose[b].position = Vec3(0.1, 0, 0);
  PositionUpdate update(std::make_unique<FailingSolver>(1));
  const PositionUpdateStats stats = update.run(w, t);
  EXPECT_TRUE(stats.elastic);
  EXPECT_GE(stats.warnings, 1);
  EXPECT_LE(stats.max_overlap, 1e-3);
  EXPECT_TRUE(w.bodies[a].x.allFinite() && w.bodies[b].x.allFinite());
}

// A box between two animated walls that close in to less than its width:
// no configuration is free of overlap. The frame goes on, with a warning,
// finite state and the overlap the elastic QP leaves.
TEST(PositionUpdate, CrushedBodySurvivesWithAWarning) {
  World w = test::empty_world(Vec3::Zero());
  const int box = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3::Zero());
  for (double side : {-1.0, 1.0}) {
    const int wall = test::add_box(w, Vec3(0.25, 2, 2), Vec3(side * 0.8, 0, 0));
    w.bodies[wall].kind = BodyKind::kAnimated;
    w.bodies[wall].path = static_cast<int>(w.paths.size());
    w.assign_mass(w.bodies[wall]);
    w.paths.emplace_back(std::vector<Keyframe>{{0.0, Pose{Vec3(side * 0.8, 0, 0), Quat::Identity()}},
                                               {1.0, Pose{Vec3(side * 0.6, 0, 0), Quat::Identity()}}},
                         Interpolation::kLinear);
  }
  FrameLoop sim(w);
  int warnings = 0;
  for (int f = 0; f < 40; ++f) warnings += sim.step().warnings;
  EXPECT_GT(warnings, 0);
  EXPECT_TRUE(w.bodies[box].x.allFinite());
  EXPECT_TRUE(w.bodies[box].q.coeffs().allFinite());
  EXPECT_LT(std::abs(w.bodies[box].x.x()), 0.1);  // squeezed symmetrically, not shot out
}

// A merged island's run starts from poses that may overlap across its parts
// (docs/frame-loop.md): the loop resolves that overlap as it resolves a
// linearisation's, and a run stopped before it could says so, which sends
// the frame back to its start poses.
TEST(PositionUpdate, AnOverlappingStartIsResolvedOrReportedAsLeft) {
  World w = test::empty_world(Vec3::Zero());
  test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(-0.47, 0, 0));
  test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.47, 0.1, 0.05),
                Quat(Eigen::AngleAxisd(0.35, Vec3(0.2, 0.3, 1.0).normalized())));
  ASSERT_FALSE(collision::find_overlaps(w, 1e-3).empty());
  const World start = w;
  const PositionTargets t = targets_at_current(w);
  PositionUpdate update(qp::Backend::Oba);
  const PositionUpdateStats resolved = update.run(w, t);
  EXPECT_FALSE(resolved.hit_iteration_cap);
  EXPECT_FALSE(resolved.overlap_left);
  EXPECT_TRUE(collision::find_overlaps(w, 1e-6).empty());

  w = start;
  w.settings.solver.max_position_iterations = 0;
  const PositionUpdateStats stopped = update.run(w, t);
  EXPECT_TRUE(stopped.hit_iteration_cap);
  EXPECT_TRUE(stopped.overlap_left);

  // From poses that overlap nowhere, a run at its cap never leaves one.
  w = start;
  w.bodies[1].x.x() = 1.2;
  w.settings.solver.max_position_iterations = 1;
  PositionTargets pressed = targets_at_current(w);
  pressed.pose[1].position.x() = 0.0;
  const PositionUpdateStats capped = update.run(w, pressed);
  EXPECT_TRUE(capped.hit_iteration_cap);
  EXPECT_FALSE(capped.overlap_left);
  EXPECT_TRUE(collision::find_overlaps(w, 1e-6).empty());
}

TEST(PositionUpdate, AnimatedPaddlePushesBoxesWithoutOverlap) {
  World w = test::empty_world();
  const int floor = test::add_box(w, Vec3(10, 10, 0.5), Vec3(0, 0, -0.5));
  w.bodies[floor].kind = BodyKind::kStatic;
  w.assign_mass(w.bodies[floor]);
  for (int i = 0; i < 5; ++i) test::add_box(w, Vec3(0.25, 0.25, 0.25), Vec3(-1.0 + 0.6 * i, 0.4, 0.25));
  const int paddle = test::add_box(w, Vec3(0.05, 1.0, 0.3), Vec3(-2.0, 0, 0.3));
  w.bodies[paddle].kind = BodyKind::kAnimated;
  w.bodies[paddle].path = 0;
  w.assign_mass(w.bodies[paddle]);
  w.paths.emplace_back(std::vector<Keyframe>{{0.0, Pose{Vec3(-2.0, 0, 0.3), Quat::Identity()}},
                                             {3.0, Pose{Vec3(3.0, 0, 0.3), Quat::Identity()}}},
                       Interpolation::kLinear);
  FrameLoop sim(w);
  for (int f = 1; f <= 90; ++f) {
    sim.step();
    const auto overlaps = collision::find_overlaps(w, 1e-6);
    EXPECT_TRUE(overlaps.empty()) << "frame " << f << ": " << overlaps.size() << " overlapping pairs";
    EXPECT_NEAR(w.bodies[paddle].x.x(), -2.0 + 5.0 * f / 90.0, 1e-9);  // the paddle keeps to its path
  }
  for (int i = 1; i <= 5; ++i) EXPECT_GT(w.bodies[i].x.x(), 3.0);  // all pushed past the paddle's end
}

// A chain of three sticks hanging from the world, released sideways.
TEST(PositionUpdate, JointedChainKeepsItsJointsTogether) {
  World w = test::empty_world();
  int previous = -1;
  for (int i = 0; i < 3; ++i) {
    // Horizontal sticks along x, end to end, from the pivot at the origin.
    const int s = test::add_box(w, Vec3(0.5, 0.05, 0.05), Vec3(0.5 + i, 0, 0));
    Joint j;
    j.body_a = s;
    j.anchor_a = Vec3(-0.5, 0, 0);
    if (previous < 0) {
      j.body_b = -1;
      j.anchor_b = Vec3::Zero();
    } else {
      j.body_b = previous;
      j.anchor_b = Vec3(0.5, 0, 0);
    }
    w.joints.push_back(j);
    previous = s;
  }
  FrameLoop sim(w);
  for (int f = 1; f <= 150; ++f) {
    sim.step();
    for (const Joint& j : w.joints) ASSERT_LT(w.joint_gap(j).norm(), 1e-6) << "frame " << f;
  }
  // It swung: the far end is well below the pivot.
  EXPECT_LT(w.bodies[2].x.z(), -0.5);
}

// The rows of a pair that has overlapped at an iterate keep the margin of its
// plane's last tilt (position_qp.cpp, add_vertex_row): the tilt times half
// the two bodies' slide past each other (only its part along the plane) and
// the vertex's turn. Sliding 2 cm with a tilt of 0.05 rad, each row of the
// pair keeps 0.05 · ½ · 0.02 = 0.5 mm more; the same step along the normal
// keeps none, nor does a pair that did not tilt or has not overlapped. When
// body a also turned by θ, its rows keep ½ θ² |u| + 0.05 θ |u| more besides,
// and b's rows nothing more.
TEST(PositionUpdate, PairRowsKeepTheMarginOfTheirPlanesLastTilt) {
  World w = test::empty_world(Vec3::Zero());
  const int a = test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 0));
  test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.1, 0, 1.01));
  PositionUpdate update(qp::Backend::Oba);
  update.find_current_contacts(w);
  ASSERT_EQ(update.close_pairs().size(), 1u);
  std::vector<ClosePair> pairs = update.close_pairs();
  ClosePair& pair = pairs[0];
  ASSERT_EQ(pair.parts.body_a, a);
  const size_t rows_a = pair.critical_a.size();
  ASSERT_GT(rows_a, 0u);
  ASSERT_GT(pair.critical_b.size(), 0u);
  const PositionTargets t = targets_at_current(w);
  std::vector<double> turns(w.bodies.size(), 0.0);

  // The bounds of the QP's vertex rows after a step `shift_a` of body a with
  // the plane tilted by `tilt`: A's rows bound from above, B's from below.
  auto row_bounds = [&](double tilt, const Vec3& shift_a, bool overlapped = true) {
    std::vector<Vec3> shifts(w.bodies.size(), Vec3::Zero());
    shifts[static_cast<size_t>(a)] = shift_a;
    pair.tilt = tilt;
    pair.overlapped = overlapped;
    PositionQp builder;
    qp::Problem p;
    builder.build(w, t, pairs, {}, LastStep{turns, shifts}, false, p);
    std::vector<double> bounds;
    for (Eigen::Index r = 0; r < p.num_constraints(); ++r)
      bounds.push_back(static_cast<size_t>(r) < rows_a ? p.u[r] : p.l[r]);
    return bounds;
  };
  const Vec3 slide(0.02, 0, 0);
  const std::vector<double> plain = row_bounds(0.0, slide);
  const std::vector<double> sliding = row_bounds(0.05, slide);
  const std::vector<double> pressing = row_bounds(0.05, Vec3(0, 0, 0.02));
  const std::vector<double> apart = row_bounds(0.05, slide, false);
  ASSERT_EQ(plain.size(), rows_a + pair.critical_b.size());
  for (size_t r = 0; r < plain.size(); ++r) {
    const double stricter = r < rows_a ? plain[r] - sliding[r] : sliding[r] - plain[r];
    EXPECT_NEAR(stricter, 0.05 * 0.5 * 0.02, 1e-12) << "row " << r;
    EXPECT_NEAR(pressing[r], plain[r], 1e-12) << "row " << r;
    EXPECT_NEAR(apart[r], plain[r], 1e-12) << "row " << r;
  }

  const double theta = 0.01;
  turns[static_cast<size_t>(a)] = theta;
  const std::vector<double> turned_untilted = row_bounds(0.0, slide);
  const std::vector<double> turned = row_bounds(0.05, slide);
  for (size_t r = 0; r < plain.size(); ++r) {
    if (r < rows_a) {
      const double arm =
          (critical_vertex_point(w, a, 0, pair.critical_a[r], pair.plane.n, true) - w.bodies[static_cast<size_t>(a)].x)
              .norm();
      const double turn_margin = 0.5 * theta * theta * arm;
      EXPECT_NEAR(plain[r] - turned_untilted[r], turn_margin, 1e-12) << "row " << r;
      EXPECT_NEAR(plain[r] - turned[r], turn_margin + 0.05 * (0.5 * 0.02 + theta * arm), 1e-12) << "row " << r;
    } else {
      EXPECT_NEAR(turned[r] - plain[r], 0.05 * 0.5 * 0.02, 1e-12) << "row " << r;
    }
  }
}

// The shortcut of solving a QP from the last QP's active set
// (solver.active_set_guess, qp::polish_guess) must give the positions that
// the interior-point solver gives, and must be taken: a settling pile's
// later QPs are its case.
TEST(PositionUpdate, TheLastActiveSetGivesTheSolversPositions) {
  World pile = test::random_pile(3, 24);
  FrameLoop sim(pile);
  for (int f = 0; f < 15; ++f) sim.step();
  // Free-flight targets from the settled state, one frame on.
  PositionTargets t = targets_at_current(pile);
  const double dt = pile.settings.frame_time;
  for (size_t i = 0; i < pile.bodies.size(); ++i) {
    const Body& b = pile.bodies[i];
    if (b.is_dynamic()) t.pose[i].position = b.x + dt * b.velocity() + 0.5 * dt * dt * pile.settings.gravity;
  }
  World with = pile, without = pile;
  without.settings.solver.active_set_guess = false;
  QpLog log;
  PositionUpdate guessing(qp::Backend::Oba), solving(qp::Backend::Oba);
  guessing.set_log(&log);
  const PositionUpdateStats a = guessing.run(with, t);
  const PositionUpdateStats b = solving.run(without, t);
  EXPECT_EQ(a.warnings, 0);
  EXPECT_EQ(b.warnings, 0);
  int guessed = 0;
  for (const QpRecord& r : log.records) guessed += r.iterations == 0 ? 1 : 0;
  EXPECT_GE(guessed, 1) << "of " << log.records.size() << " QPs";
  for (size_t i = 0; i < pile.bodies.size(); ++i) {
    EXPECT_LE((with.bodies[i].x - without.bodies[i].x).norm(), 1e-6) << pile.bodies[i].name;
  }
  EXPECT_NEAR(a.objective, b.objective, 1e-6 * std::max(1.0, b.objective));
}

}  // namespace
}  // namespace oba
