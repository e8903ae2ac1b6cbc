// The QP of one iteration of the position update (sections 3.1.2-3.1.4).
//
// Variables, per dynamic body i: the perturbation Δx_i and Δr_i (the target
// deficits ΔΔx = Δx − Δx_tgt and ΔΔr = Δr − Δr_tgt of equation (4) are
// eliminated into the objective, which saves six variables and six equality
// rows per body), for the bodies that some close pair or joint constrains
// (the others go straight to their targets); per close pair: δx, δy and the plane offset d (free, zero
// curvature). Static and animated bodies have no variables: their Δ is zero.
//
// Objective (5):  Σ |Δx − Δx_tgt|² + D² |Δr − Δr_tgt|²
//   or (6):       Σ m |Δx − Δx_tgt|² + (Δr − Δr_tgt)ᵀ I_world (Δr − Δr_tgt)
// Rows, per critical vertex q of body A (eq. 11) or B (eq. 12):
//   n·Δx − (n × (q − x))·Δr + (nx·q̃) δx + (ny·q̃) δy − d̃  ≤ −n·q̃   (A)
//                                                         ≥ −n·q̃   (B)
// with q̃ = q − o measured from a point o of the plane near the pair, and
// d̃ = d − n·o, so that the coefficients stay of the size of the bodies
// however far from the world origin the pair is (better conditioning,
// same constraint). Per joint (eq. 26), three equality rows:
//   Δx_a − [q_a − x_a]× Δr_a − Δx_b + [q_b − x_b]× Δr_b = q_b − q_a
// where q_a, q_b are the current positions of the common point on each body;
// writing q_b − q_a (not 0) also closes any drift left by linearisation.
// Bounds: each coordinate of Δr within ±rotation_bound (section 3.1.6).
//
// The elastic form adds one slack s ≥ 0 per non-overlap row, with a steep
// cost, so that it is always feasible: it is the last resort of the rollback
// when even the run's starting positions give an infeasible QP (a body
// crushed between animated walls, or a merged island that starts
// overlapping), and finds the least-overlapping positions.
#pragma once

#include <span>
#include <vector>

#include "oba/qp/problem_builder.h"
#include "oba/sim/close_pair.h"
#include "oba/world/world.h"

namespace oba {

struct PositionTargets {
  std::vector<Pose> pose;  // per body: where free flight (or RD) would take it
};

// The loop's last step, per body, whose second-order errors the next QP's
// rows keep margins for (position_qp.cpp, add_vertex_row), with each pair's
// ClosePair::tilt. Empty, or zeros, before a run's first QP.
struct LastStep {
  std::span<const double> turns;  // the angle each body turned by, rad
  std::span<const Vec3> shifts;   // each body's translation, m
};

class PositionQp {
 public:
  // Builds the QP at the bodies' current poses in `world`, with the rows of
  // `joints` (the world's, or an island's: sim/islands.h). Each vertex row
  // keeps the margins that the `last` step's turn of its body and tilt of
  // its pair's plane would need (position_qp.cpp).
  void build(const World& world, const PositionTargets& targets, std::span<const ClosePair> pairs,
             std::span<const Joint> joints, const LastStep& last, bool elastic, qp::Problem& out);

  // Variable index of Δx of body b, or -1 if it has none: static, animated,
  // or constrained by nothing.
  int body_variable(int body) const { return layout_.body_var[static_cast<size_t>(body)]; }
  // Variable index of Δr of body b, or -1 if it has none: also a round body
  // (Shape::is_round) that no joint holds, whose optimum Δr is its target's.
  int turn_variable(int body) const { return layout_.turn_var[static_cast<size_t>(body)]; }

  int num_vertex_rows() const { return vertex_rows_; }

  // Sets each pair's load from the row duals `y` of the QP last built.
  void read_loads(Eigen::Ref<const Eigen::VectorXd> y, std::span<ClosePair> pairs) const;

  // Where a QP keeps each body's, pair's and joint's variables and rows.
  struct Layout {
    std::vector<int> body_var, turn_var;        // per body, as body_variable, turn_variable
    std::vector<int> pair_var, first_row, rows_a;  // per pair: δx, its first row, A's rows
    int joint_row = 0;                          // the first joint row
    bool elastic = false;
  };
  const Layout& layout() const { return layout_; }

  // Moves duals (y, z) of a QP built earlier in the frame, with layout
  // `earlier`, to where the same rows and variables are in the QP last
  // built; what is new since gets 0. Within a frame S and C only grow, so
  // the earlier pairs and critical vertices are each a prefix of today's.
  // y and z have the sizes of the QP last built (rows, variables). Returns
  // false (and leaves y, z alone) when either QP is elastic.
  bool carry_duals(const Layout& earlier, Eigen::Ref<const Eigen::VectorXd> y_earlier,
                   Eigen::Ref<const Eigen::VectorXd> z_earlier, Eigen::Ref<Eigen::VectorXd> y,
                   Eigen::Ref<Eigen::VectorXd> z) const;

 private:
  void add_vertex_row(const World& world, const ClosePair& pair, int pair_var, const Vec3& origin, int body,
                      const Vec3& q, bool side_a, int slack);
  // The bend of each pressed pair of spheres, added to the objective.
  void add_curvature(const World& world, std::span<const ClosePair> pairs);

  qp::ProblemBuilder builder_;
  Layout layout_;
  std::vector<double> press_;  // per body, Σ load/D of its curved pairs
  LastStep last_;  // build's, while it runs
  int vertex_rows_ = 0;
};

// The world point of critical vertex `vertex` of a part, at the body's pose.
// For collision::kSphereSupport, the sphere's point nearest the plane: its
// centre moved by the radius towards the other part. Written for that point,
// (11) and (12) are exactly the linearised "centre at least r from the
// plane" (critical_vertices.h), since n·(c ∓ r n) = n·c ∓ r while the
// tangential and lever terms of the point and of the centre agree.
Vec3 critical_vertex_point(const World& world, int body, int part, int vertex, const Vec3& n, bool side_a);

// Target deficit of a pose against its target: Δx_tgt = x_tgt − x and the
// rotation vector Δr_tgt of R_tgt R⁻¹ (equation 3).
void target_perturbation(const Pose& current, const Pose& target, Vec3& dx, Vec3& dr);

}  // namespace oba
