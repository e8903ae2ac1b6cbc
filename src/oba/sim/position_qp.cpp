#include "oba/sim/position_qp.h"

#include "oba/collision/critical_vertices.h"
#include "oba/geometry/rotation.h"

namespace oba {
namespace {

// Cost of a unit of slack in the elastic form, against objective terms of
// order (frame motion)²: overlap is traded for target distance only when
// nothing else is possible.
constexpr double kSlackLinearCost = 1e4;
constexpr double kSlackQuadraticCost = 1e6;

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
                       bool elastic, qp::Problem& out) {
  builder_.clear();
  vertex_rows_ = 0;
  const SolverSettings& s = world.settings.solver;
  const double bound = s.rotation_bound;

  // Body variables and the objective, (5) or (6), for the dynamic bodies
  // that a close pair or a joint constrains; any other body's optimum is its
  // target, which the caller puts it at exactly.
  body_var_.assign(world.bodies.size(), -1);
  auto mark = [&](int b) {
    if (b >= 0 && world.bodies[static_cast<size_t>(b)].is_dynamic()) body_var_[static_cast<size_t>(b)] = 0;
  };
  for (const ClosePair& pair : pairs) {
    mark(pair.parts.body_a);
    mark(pair.parts.body_b);
  }
  for (const Joint& j : world.joints) {
    mark(j.body_a);
    mark(j.body_b);
  }
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    const Body& b = world.bodies[i];
    if (body_var_[i] < 0) continue;
    const int v = builder_.add_variable();
    for (int k = 1; k < 3; ++k) builder_.add_variable();
    for (int k = 0; k < 3; ++k) builder_.add_variable(-bound, bound);
    body_var_[i] = v;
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
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) {
        if (wx(r, c) != 0.0) builder_.add_quadratic(v + r, v + c, 2.0 * wx(r, c));
        if (wr(r, c) != 0.0) builder_.add_quadratic(v + 3 + r, v + 3 + c, 2.0 * wr(r, c));
      }
      builder_.add_linear(v + r, -2.0 * gx[r]);
      builder_.add_linear(v + 3 + r, -2.0 * gr[r]);
    }
    builder_.add_constant(dx_tgt.dot(gx) + dr_tgt.dot(gr));
  }

  // Close pairs: δx, δy, d̃ and a row per critical vertex, equations (11)-(12).
  // The plane turns by at most the rotation bound, like the bodies: nothing
  // in the objective holds δx, δy, and when a pair is aligned exactly (two
  // spheres one above the other) their coefficients nx·q, ny·q are of
  // rounding size, which a free tilt of 1e17 turns into room enough to
  // leave the pair overlapping in a QP that reports optimal.
  for (const ClosePair& pair : pairs) {
    const int pv = builder_.add_variable(-bound, bound);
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
  for (const Joint& j : world.joints) {
    const Body& a = world.bodies[static_cast<size_t>(j.body_a)];
    const Vec3 qa = a.x + a.q * j.anchor_a;
    Vec3 qb = j.anchor_b;
    const Body* b = nullptr;
    if (j.body_b >= 0) {
      b = &world.bodies[static_cast<size_t>(j.body_b)];
      qb = b->x + b->q * j.anchor_b;
    }
    const int va = body_var_[static_cast<size_t>(j.body_a)];
    const int vb = j.body_b >= 0 ? body_var_[static_cast<size_t>(j.body_b)] : -1;
    const Mat3 wa = cross_matrix(qa - a.x);
    const Mat3 wb = b != nullptr ? cross_matrix(qb - b->x) : Mat3::Zero();
    for (int k = 0; k < 3; ++k) {
      const double rhs = qb[k] - qa[k];
      const int row = builder_.add_row(rhs, rhs);
      if (va >= 0) {
        builder_.add_coefficient(row, va + k, 1.0);
        for (int c = 0; c < 3; ++c) builder_.add_coefficient(row, va + 3 + c, -wa(k, c));
      }
      if (vb >= 0) {
        builder_.add_coefficient(row, vb + k, -1.0);
        for (int c = 0; c < 3; ++c) builder_.add_coefficient(row, vb + 3 + c, wb(k, c));
      }
    }
  }
  builder_.build(out);
}

void PositionQp::add_vertex_row(const World& world, const ClosePair& pair, int pair_var, const Vec3& origin,
                                int body, const Vec3& q, bool side_a, int slack) {
  const collision::SeparatingPlane& plane = pair.plane;
  const Vec3 qt = q - origin;
  const double rhs = -plane.n.dot(qt);
  const int row = side_a ? builder_.add_row(-qp::kInfinity, rhs) : builder_.add_row(rhs, qp::kInfinity);
  const int v = body_var_[static_cast<size_t>(body)];
  if (v >= 0) {
    const Vec3 lever = plane.n.cross(q - world.bodies[static_cast<size_t>(body)].x);
    for (int k = 0; k < 3; ++k) {
      builder_.add_coefficient(row, v + k, plane.n[k]);
      builder_.add_coefficient(row, v + 3 + k, -lever[k]);
    }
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
