#include "oba/sim/position_qp.h"

#include <algorithm>

#include "oba/collision/critical_vertices.h"
#include "oba/geometry/rotation.h"

namespace oba {
namespace {

// Cost of a unit of slack in the elastic form, against objective terms of
// order (frame motion)²: overlap is traded for target distance only when
// nothing else is possible.
constexpr double kSlackLinearCost = 1e4;
constexpr double kSlackQuadraticCost = 1e6;

// The curvature terms may take at most this share of a body's own curvature
// in the objective, so that the QP stays strictly convex however many
// pressed pairs a body has.
constexpr double kCurvatureShare = 0.9;

// The weight w of a body's translation in the objective, w |Δx − Δx_tgt|².
double translation_weight(const World& world, const Body& b) {
  return world.settings.solver.objective == PositionObjective::kDiameterWeighted ? 1.0 : b.mass;
}

// The world centres of the pair's two parts if both are spheres.
bool sphere_centres(const World& world, const ClosePair& pair, Vec3& ca, Vec3& cb) {
  const Body& a = world.bodies[static_cast<size_t>(pair.parts.body_a)];
  const Body& b = world.bodies[static_cast<size_t>(pair.parts.body_b)];
  const ConvexPart& pa = world.shape_of(a).parts()[static_cast<size_t>(pair.parts.part_a)];
  const ConvexPart& pb = world.shape_of(b).parts()[static_cast<size_t>(pair.parts.part_b)];
  if (!pa.is_sphere() || !pb.is_sphere()) return false;
  ca = a.x + a.q * pa.center;
  cb = b.x + b.q * pb.center;
  return true;
}

}  // namespace

void target_perturbation(const Pose& current, const Pose& target, Vec3& dx, Vec3& dr) {
  dx = target.position - current.position;
  dr = rotation_vector_from_quat(target.orientation * current.orientation.conjugate());
}

Vec3 critical_vertex_point(const World& world, int body, int part, int vertex, const Vec3& n, bool side_a) {
  const Body& b = world.bodies[static_cast<size_t>(body)];
  const ConvexPart& p = world.shape_of(b).parts()[static_cast<size_t>(part)];
  if (vertex == collision::kSphereSupport) {
    // A's sphere reaches towards B along +n, B's towards A along −n.
    return b.x + b.q * p.center + (side_a ? p.radius : -p.radius) * n;
  }
  return b.x + b.q * p.polyhedron.vertices()[static_cast<size_t>(vertex)];
}

void PositionQp::build(const World& world, const PositionTargets& targets, std::span<const ClosePair> pairs,
                       std::span<const Joint> joints, const LastStep& last, bool elastic, qp::Problem& out) {
  builder_.clear();
  last_ = last;
  vertex_rows_ = 0;
  const SolverSettings& s = world.settings.solver;
  const double bound = s.rotation_bound;

  // Body variables and the objective, (5) or (6), for the dynamic bodies
  // that a close pair or a joint constrains; any other body's optimum is its
  // target, which the caller puts it at exactly.
  // A round body (one sphere about its centre of mass) that no joint holds
  // gets no Δr: no row depends on its orientation, so its optimum Δr is its
  // target's, which the caller applies exactly. Kept as a variable, the
  // rotation bound would spread a fast spin over several QPs for nothing.
  layout_.body_var.assign(world.bodies.size(), -1);
  layout_.turn_var.assign(world.bodies.size(), -1);
  auto mark = [&](int b, bool turns) {
    if (b < 0 || !world.bodies[static_cast<size_t>(b)].is_dynamic()) return;
    layout_.body_var[static_cast<size_t>(b)] = 0;
    if (turns || !world.shape_of(world.bodies[static_cast<size_t>(b)]).is_round()) layout_.turn_var[static_cast<size_t>(b)] = 0;
  };
  for (const ClosePair& pair : pairs) {
    mark(pair.parts.body_a, false);
    mark(pair.parts.body_b, false);
  }
  for (const Joint& j : joints) {
    mark(j.body_a, true);
    mark(j.body_b, true);
  }
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    const Body& b = world.bodies[i];
    if (layout_.body_var[i] < 0) continue;
    const int v = builder_.add_variable();
    for (int k = 1; k < 3; ++k) builder_.add_variable();
    layout_.body_var[i] = v;
    const bool turns = layout_.turn_var[i] >= 0;
    if (turns) {
      layout_.turn_var[i] = builder_.add_variable(-bound, bound);
      for (int k = 1; k < 3; ++k) builder_.add_variable(-bound, bound);
    }
    Vec3 dx_tgt, dr_tgt;
    target_perturbation(b.pose(), targets.pose[i], dx_tgt, dr_tgt);
    // w |Δ − Δ_tgt|² = ½ (2w) Δ² − 2w Δ_tgt·Δ + w |Δ_tgt|².
    Mat3 wx = Mat3::Identity(), wr;
    if (s.objective == PositionObjective::kDiameterWeighted) {
      const double diameter = world.shape_of(b).diameter();
      wr = diameter * diameter * Mat3::Identity();
    } else {
      wx *= b.mass;
      wr = b.inertia_world();
    }
    const Vec3 gx = wx * dx_tgt, gr = wr * dr_tgt;
    const int vr = layout_.turn_var[i];
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) {
        if (wx(r, c) != 0.0) builder_.add_quadratic(v + r, v + c, 2.0 * wx(r, c));
        if (turns && wr(r, c) != 0.0) builder_.add_quadratic(vr + r, vr + c, 2.0 * wr(r, c));
      }
      builder_.add_linear(v + r, -2.0 * gx[r]);
      if (turns) builder_.add_linear(vr + r, -2.0 * gr[r]);
    }
    builder_.add_constant(dx_tgt.dot(gx) + (turns ? dr_tgt.dot(gr) : 0.0));
  }

  // Close pairs: δx, δy, d̃ and a row per critical vertex, equations (11)-(12).
  // The plane turns by at most the rotation bound, like the bodies: nothing
  // in the objective holds δx, δy, and when a pair is aligned exactly (two
  // spheres one above the other) their coefficients nx·q, ny·q are of
  // rounding size, which a free tilt of 1e17 turns into room enough to
  // leave the pair overlapping in a QP that reports optimal.
  layout_.pair_var.clear();
  layout_.first_row.clear();
  layout_.rows_a.clear();
  layout_.elastic = elastic;
  for (const ClosePair& pair : pairs) {
    layout_.first_row.push_back(builder_.num_rows());
    layout_.rows_a.push_back(static_cast<int>(pair.critical_a.size()));
    const int pv = builder_.add_variable(-bound, bound);
    layout_.pair_var.push_back(pv);
    builder_.add_variable(-bound, bound);
    builder_.add_variable();
    const collision::PartPair& pp = pair.parts;
    const Vec3& n = pair.plane.n;
    const Vec3 middle = 0.5 * (world.bodies[static_cast<size_t>(pp.body_a)].x + world.bodies[static_cast<size_t>(pp.body_b)].x);
    const Vec3 origin = pair.plane.d * n + middle - n.dot(middle) * n;
    for (int vertex : pair.critical_a) {
      const Vec3 q = critical_vertex_point(world, pp.body_a, pp.part_a, vertex, n, true);
      const int slack = elastic ? builder_.add_variable(0.0, qp::kInfinity, kSlackLinearCost) : -1;
      add_vertex_row(world, pair, pv, origin, pp.body_a, q, true, slack);
    }
    for (int vertex : pair.critical_b) {
      const Vec3 q = critical_vertex_point(world, pp.body_b, pp.part_b, vertex, n, false);
      const int slack = elastic ? builder_.add_variable(0.0, qp::kInfinity, kSlackLinearCost) : -1;
      add_vertex_row(world, pair, pv, origin, pp.body_b, q, false, slack);
    }
  }

  // Joints, equation (26).
  layout_.joint_row = builder_.num_rows();
  for (const Joint& j : joints) {
    const Body& a = world.bodies[static_cast<size_t>(j.body_a)];
    const Vec3 qa = a.x + a.q * j.anchor_a;
    Vec3 qb = j.anchor_b;
    const Body* b = nullptr;
    if (j.body_b >= 0) {
      b = &world.bodies[static_cast<size_t>(j.body_b)];
      qb = b->x + b->q * j.anchor_b;
    }
    const int va = layout_.body_var[static_cast<size_t>(j.body_a)];
    const int vb = j.body_b >= 0 ? layout_.body_var[static_cast<size_t>(j.body_b)] : -1;
    const int ra = layout_.turn_var[static_cast<size_t>(j.body_a)];
    const int rb = j.body_b >= 0 ? layout_.turn_var[static_cast<size_t>(j.body_b)] : -1;
    const Mat3 wa = cross_matrix(qa - a.x);
    const Mat3 wb = b != nullptr ? cross_matrix(qb - b->x) : Mat3::Zero();
    for (int k = 0; k < 3; ++k) {
      const double rhs = qb[k] - qa[k];
      const int row = builder_.add_row(rhs, rhs);
      if (va >= 0) {
        builder_.add_coefficient(row, va + k, 1.0);
        for (int c = 0; c < 3; ++c) builder_.add_coefficient(row, ra + c, -wa(k, c));
      }
      if (vb >= 0) {
        builder_.add_coefficient(row, vb + k, -1.0);
        for (int c = 0; c < 3; ++c) builder_.add_coefficient(row, rb + c, wb(k, c));
      }
    }
  }
  add_curvature(world, pairs);
  builder_.build(out);
  last_ = {};
}

void PositionQp::read_loads(Eigen::Ref<const Eigen::VectorXd> y, std::span<ClosePair> pairs) const {
  if (y.size() != builder_.num_rows()) return;
  for (size_t k = 0; k < pairs.size() && k < layout_.first_row.size(); ++k) {
    ClosePair& pair = pairs[k];
    const int rows = static_cast<int>(pair.critical_a.size() + pair.critical_b.size());
    pair.load = rows > 0 ? y.segment(layout_.first_row[k], rows).cwiseAbs().maxCoeff() : 0.0;
  }
}

bool PositionQp::carry_duals(const Layout& earlier, Eigen::Ref<const Eigen::VectorXd> y_earlier,
                             Eigen::Ref<const Eigen::VectorXd> z_earlier, Eigen::Ref<Eigen::VectorXd> y,
                             Eigen::Ref<Eigen::VectorXd> z) const {
  if (earlier.elastic || layout_.elastic || earlier.pair_var.size() > layout_.pair_var.size()) return false;
  y.setZero();
  z.setZero();
  auto carry = [&](int from, int to, int count, const Eigen::Ref<const Eigen::VectorXd>& src,
                   Eigen::Ref<Eigen::VectorXd> dst) {
    if (from >= 0 && to >= 0) dst.segment(to, count) = src.segment(from, count);
  };
  for (size_t b = 0; b < layout_.body_var.size() && b < earlier.body_var.size(); ++b) {
    carry(earlier.body_var[b], layout_.body_var[b], 3, z_earlier, z);
    carry(earlier.turn_var[b], layout_.turn_var[b], 3, z_earlier, z);
  }
  for (size_t k = 0; k < earlier.pair_var.size(); ++k) {
    carry(earlier.pair_var[k], layout_.pair_var[k], 3, z_earlier, z);
    const int rows_a = earlier.rows_a[k];
    const int end = k + 1 < earlier.first_row.size() ? earlier.first_row[k + 1] : earlier.joint_row;
    const int rows_b = end - earlier.first_row[k] - rows_a;
    carry(earlier.first_row[k], layout_.first_row[k], rows_a, y_earlier, y);
    carry(earlier.first_row[k] + rows_a, layout_.first_row[k] + layout_.rows_a[k], rows_b, y_earlier, y);
  }
  const int joint_rows = static_cast<int>(y_earlier.size()) - earlier.joint_row;
  carry(earlier.joint_row, layout_.joint_row, joint_rows, y_earlier, y);
  return true;
}

// Two spheres must keep their centres r_a + r_b apart. The rows (11)-(12)
// hold that on the plane through the contact, which is right to first order
// and conservative, but the true constraint bends away from that plane:
// the exact distance |c_b − c_a| grows as the centres slide past each other.
// Without the bend in the model, the QP slides the spheres along the plane,
// the next iteration finds them apart and brings them back, and the iterates
// creep towards the optimum by a factor of about ρ/D per QP, where ρ is how
// far the targets press into the contact: close to one for a sphere deep in
// a pile (the Hourglass's slow frames, docs/position-update.md). The
// remedy is Newton's (the Hessian of the Lagrangian in sequential quadratic
// programming): add −λ ∇²|c_b − c_a| = −(λ/D)(I − n nᵀ) on the centres'
// relative motion, with λ the pair's load from the last QP and D the centres'
// distance. The term lowers the objective's curvature, so it is scaled down
// per pair to keep every body's translation block positive definite.
void PositionQp::add_curvature(const World& world, std::span<const ClosePair> pairs) {
  press_.assign(world.bodies.size(), 0.0);
  Vec3 ca, cb;
  for (const ClosePair& pair : pairs) {
    if (pair.load <= 0.0 || !sphere_centres(world, pair, ca, cb)) continue;
    // A pair with a body that cannot move bends the other one's block by P
    // alone, where a pair of two moving bodies may take up to 2P from each.
    const bool both_move = layout_.body_var[static_cast<size_t>(pair.parts.body_a)] >= 0 &&
                           layout_.body_var[static_cast<size_t>(pair.parts.body_b)] >= 0;
    const double bend = (both_move ? 1.0 : 0.5) * pair.load / (cb - ca).norm();
    press_[static_cast<size_t>(pair.parts.body_a)] += bend;
    press_[static_cast<size_t>(pair.parts.body_b)] += bend;
  }
  // [P −P; −P P] ⪯ 2 (P ⊕ P): a body whose pairs' bends (halved for pairs
  // with a body that cannot move) sum to at most kCurvatureShare of its
  // weight w keeps (1 − kCurvatureShare) 2w of its curvature 2w.
  auto share = [&](int body) {
    const Body& b = world.bodies[static_cast<size_t>(body)];
    const double press = press_[static_cast<size_t>(body)];
    if (layout_.body_var[static_cast<size_t>(body)] < 0 || press <= 0.0) return 1.0;
    return std::min(1.0, kCurvatureShare * translation_weight(world, b) / press);
  };
  for (const ClosePair& pair : pairs) {
    if (pair.load <= 0.0 || !sphere_centres(world, pair, ca, cb)) continue;
    const double distance = (cb - ca).norm();
    const Vec3 n = (cb - ca) / distance;
    const double bend = std::min(share(pair.parts.body_a), share(pair.parts.body_b)) * pair.load / distance;
    const Mat3 term = bend * (Mat3::Identity() - n * n.transpose());
    const int va = layout_.body_var[static_cast<size_t>(pair.parts.body_a)];
    const int vb = layout_.body_var[static_cast<size_t>(pair.parts.body_b)];
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) {
        if (va >= 0) builder_.add_quadratic(va + r, va + c, -term(r, c));
        if (vb >= 0) builder_.add_quadratic(vb + r, vb + c, -term(r, c));
      }
      if (va < 0 || vb < 0) continue;
      for (int c = 0; c < 3; ++c) builder_.add_quadratic(va + r, vb + c, term(r, c));
    }
  }
}

void PositionQp::add_vertex_row(const World& world, const ClosePair& pair, int pair_var, const Vec3& origin,
                                int body, const Vec3& q, bool side_a, int slack) {
  const collision::SeparatingPlane& plane = pair.plane;
  const Vec3 qt = q - origin;
  // Rows (11)-(12) move the vertex by Δr × u, where the body's turn moves it
  // by R(Δr) u − u, whose second-order part ½ Δr × (Δr × u) is at most
  // ½ θ² |u| long (θ = |Δr|): the QP's point is feasible, the bodies at the
  // next iterate may overlap by that much. The next QP then undoes it with a
  // turn of the same size, which can overlap again: Cubejam's frame 7
  // alternated between two iterates overlapping by 0.1 mm until the loop's
  // cap of 50 QPs. Each row keeps the margin the body's last turn would need;
  // the turns shrink as the loop converges, and the margins with them, so
  // the loop's fixed point (no step, no margin) is unchanged. A body
  // without Δr has not turned: its rows keep no margin.
  //
  // The plane's tilt has a second-order error of its own. The rows are
  // linear in δ = (δx, δy) and in the vertex's motion Δq; the true condition
  // on the tilted plane n + δx nx + δy ny, turning about a point that moves
  // by Δo, also has the product δ·(t·(Δq − Δo)), t the tangents, which the
  // rows drop. Any Δo is allowed (d̃ is free), and with Δo the mean of the
  // two bodies' translations the product is at most |δ| (½ |P(Δx_a − Δx_b)|
  // + θ|u|): the tilt times how far the two bodies slide past each other
  // (P = I − n nᵀ) and the vertex turns. In a landing pile the QPs tilt
  // planes by up to the rotation bound, and that product, not the turn's,
  // kept iterates overlapping up to the loop's cap (docs/position-update.md,
  // "Tilt margin"). The rows of a pair that has overlapped at an iterate
  // keep that margin, with the last step's tilt, slide and turn standing in
  // for this step's, as for the turn margin; it shrinks with the steps.
  // Other pairs keep none: kept on every pair, the margin held Cubejam's
  // sliding cubes awake for longer.
  const int vr = layout_.turn_var[static_cast<size_t>(body)];
  const Vec3 u = q - world.bodies[static_cast<size_t>(body)].x;
  const double turn = vr >= 0 && !last_.turns.empty() ? last_.turns[static_cast<size_t>(body)] : 0.0;
  double margin = 0.5 * turn * turn * u.norm();
  if (pair.overlapped && pair.tilt > 0.0 && !last_.shifts.empty()) {
    const Vec3 slide = last_.shifts[static_cast<size_t>(pair.parts.body_a)] -
                       last_.shifts[static_cast<size_t>(pair.parts.body_b)];
    const Vec3 across = slide - plane.n.dot(slide) * plane.n;
    margin += pair.tilt * (0.5 * across.norm() + turn * u.norm());
  }
  const double rhs = -plane.n.dot(qt);
  const int row =
      side_a ? builder_.add_row(-qp::kInfinity, rhs - margin) : builder_.add_row(rhs + margin, qp::kInfinity);
  const int v = layout_.body_var[static_cast<size_t>(body)];
  if (v >= 0) {
    for (int k = 0; k < 3; ++k) builder_.add_coefficient(row, v + k, plane.n[k]);
  }
  if (vr >= 0) {
    const Vec3 lever = plane.n.cross(u);
    for (int k = 0; k < 3; ++k) builder_.add_coefficient(row, vr + k, -lever[k]);
  }
  builder_.add_coefficient(row, pair_var, pair.nx.dot(qt));
  builder_.add_coefficient(row, pair_var + 1, pair.ny.dot(qt));
  builder_.add_coefficient(row, pair_var + 2, -1.0);
  if (slack >= 0) {
    // The slack relaxes the row towards overlap: A's side may exceed d by s,
    // B's fall short of it by s.
    builder_.add_coefficient(row, slack, side_a ? -1.0 : 1.0);
    builder_.add_quadratic(slack, slack, kSlackQuadraticCost);
  }
  ++vertex_rows_;
}

}  // namespace oba
