// The acceleration update (section 3.2.2): accelerations a, α of the bodies
// in contact, with the contact forces implicit, by a QP iterated over the
// tips of the acceleration cones.
//
// Variables: per body in contact a and α; per contact the relative contact
// acceleration a(q). Rows:
//   a(q) = (a_b + α_b × r_b) − (a_a + α_a × r_a)                        (21)
//   frictionless (μ = 0):  n·a(q) ≥ 0                                     (22)
//   with friction:  (μ⁻¹ n + cos(πh/4) nx + sin(πh/4) ny)·(a(q) − â(q)) ≥ 0,
//                   h = 0..7: a(q) in the cone of slope μ with tip â(q)    (25)
//                   (without (25)'s cos(π/8) on n: see acceleration_update.cpp)
//   joints: zero relative acceleration of the common point, centripetal and
//   gyroscopic terms included (section 3.3)
// Objective (23): Σ −m g·a + ½ m a·a + ½ αᵀ I α.
//
// The tips start at â(q) = −v_rel(q)/Δt, the acceleration that halts the
// contact in one frame. After a solve, a contact whose cone rows are mixed,
// some tight and some slack (the non-physical "side" case), has its tip
// moved under a(q): â(q) ← a(q) − (n·a(q)) n (24), and the QP is solved
// again, at most `acceleration_iterations` times (20 by default; the paper
// used 3), until no side case is left or no tip moved by what one frame can
// show (overlap tolerance × diameter / Δt²). The QP is built once per call: re-solves
// rewrite the moved cones' row bounds and warm-start the interior point from
// the previous solution. The first solve of a frame tries the last frame's
// solution, carried per contact (contact_warm_start.h), as a guess
// (qp::polish_guess).
//
// The QP goes through the general KKT path (stage_qp_settings), a(q) a
// variable of its own: substituting (21) into the cone rows and solving the
// body-only QP by its normal equations measured slower
// (docs/contact-response.md).
//
// α is the angular acceleration due to contact torques, τ = I α: the
// torque-free part of the rotation (the tumbling of an asymmetric body) is
// free flight's, so a body that nothing touches gets a = g, α = 0.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "oba/qp/problem_builder.h"
#include "oba/qp/solver.h"
#include "oba/sim/contact_warm_start.h"
#include "oba/sim/friction_cone.h"
#include "oba/sim/qp_log.h"
#include "oba/sim/response_bodies.h"
#include "oba/world/world.h"

namespace oba {

struct AccelerationUpdateStats {
  int qps = 0;
  int side_cases = 0;  // left after the last iteration (at the cap, or tips that no longer move)
  int warnings = 0;
  double seconds = 0.0;
};

class AccelerationUpdate {
 public:
  explicit AccelerationUpdate(qp::Backend backend);

  // Sets a and α of every dynamic body: from the QP for those in static
  // contact (v⁺ = 0, section 3.2.2) or linked by joints, gravity alone for
  // the others. Receding contacts carry no force.
  AccelerationUpdateStats apply(World& world, std::span<const collision::Contact> contacts);
  // The same for one island (sim/islands.h): its `bodies` (dynamic) get
  // gravity alone unless the QP over its contacts and `joints` says otherwise.
  AccelerationUpdateStats apply(World& world, std::span<const collision::Contact> contacts,
                                std::span<const Joint> joints, std::span<const int> bodies);

  // Whether body b had variables in the last QP (touched by a contact or joint).
  bool in_last_qp(int body) const { return bodies_.variable(body) >= 0; }

  // The relative contact accelerations a(q) of the last solve, per static contact.
  const std::vector<Vec3>& contact_accelerations() const { return contact_accel_; }

  // Records every QP solved from now on into `log` (nullptr: none).
  void set_log(QpLog* log) { log_ = log; }

  // Forgets the last frame's solution (the warm start of the next frame's
  // first QP), as a fresh simulation would have it.
  void reset_warm_start() { memory_.clear(); }

 private:
  AccelerationUpdateStats solve(World& world, std::span<const collision::Contact> contacts,
                                std::span<const Joint> joints);
  void build(const World& world, std::span<const collision::Contact> contacts);

  std::unique_ptr<qp::Solver> solver_;
  std::unique_ptr<qp::Solver> fallback_;  // Clp, made when a solve fails (stage_qp.h)
  QpLog* log_ = nullptr;
  qp::ProblemBuilder builder_;
  qp::Problem problem_;
  // The last solve's and the last solved one's, kept for their storage
  // (qp/storage.h).
  qp::Result result_, solved_result_;
  ResponseBodies bodies_;
  std::span<const Joint> joints_;  // those of the call being solved
  std::vector<collision::Contact> static_contacts_;  // those of the last call's contacts that carry force
  std::vector<Vec3> tips_;         // â(q) per contact
  std::vector<double> friction_;   // μ per contact
  std::vector<double> visible_move_;  // per contact, the least tip move the iteration goes on for
  std::vector<int> contact_var_;   // first variable of a(q) per contact
  std::vector<int> cone_row_;      // first of the 8 cone rows per contact, -1 if frictionless
  std::vector<ContactBlock> blocks_;  // a(q) and its rows (21), cone per contact
  ContactWarmStart memory_;           // the last frame's solution, per contact
  Eigen::VectorXd guess_x_, guess_y_, guess_z_;
  std::vector<Vec3> contact_accel_;
};

}  // namespace oba
