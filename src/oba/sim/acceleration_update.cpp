#include "oba/sim/acceleration_update.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <utility>

#include "oba/geometry/rotation.h"
#include "oba/sim/stage_qp.h"

namespace oba {
namespace {

// A cone row is tight when side·(a(q) − â(q)) is at most this, relative to
// |a(q)| + |â(q)| + |g|.
constexpr double kTightTolerance = 1e-7;

// Acceleration of a body's material point beyond a + α × r: the centripetal
// ω × (ω × r) and the gyroscopic γ × r with γ = −I⁻¹(ω × I ω), which the
// rotation of an asymmetric body has even without torque.
Vec3 velocity_product_terms(const Body& b, const Vec3& point) {
  const Vec3 r = point - b.x;
  const Vec3 w = b.angular_velocity();
  Vec3 extra = w.cross(w.cross(r));
  if (b.is_dynamic()) {
    const Vec3 gamma = -(b.inv_inertia_world() * w.cross(b.inertia_world() * w));
    extra += gamma.cross(r);
  }
  return extra;
}

// Inward normal of side h of the octagonal acceleration cone of slope μ:
// μ⁻¹ n + cos(πh/4) nx + sin(πh/4) ny. Equation (25) has μ⁻¹ cos(π/8) n,
// which puts the octagon inside the circular cone; its dual, the implicit
// friction force, then reaches μ / cos(π/8) ≈ 1.08 μ, more than Coulomb's
// law allows. Without the factor the octagon circumscribes the acceleration
// cone and its dual is the octagon inscribed in the friction cone, the same
// cone (15) the momentum update uses: friction between μ cos(π/8) and μ.
// (docs/contact-response.md)
Vec3 acceleration_cone_side(const collision::Contact& c, double mu, int h) {
  return c.n / mu + cone_side_direction(c, h);
}

}  // namespace

AccelerationUpdate::AccelerationUpdate(qp::Backend backend) : solver_(qp::make_solver(backend, stage_qp_settings())) {}

void AccelerationUpdate::build(const World& world, std::span<const collision::Contact> contacts) {
  builder_.clear();
  for (int k = 0; k < bodies_.num_variables(); ++k) builder_.add_variable();
  const Vec3 g = world.settings.gravity;

  // Objective (23): −m g·a + ½ m a·a + ½ αᵀ I α.
  for (int b : bodies_.bodies()) {
    const Body& body = world.bodies[static_cast<size_t>(b)];
    const int v = bodies_.variable(b);
    const Mat3 inertia = body.inertia_world();
    for (int r = 0; r < 3; ++r) {
      builder_.add_quadratic(v + r, v + r, body.mass);
      builder_.add_linear(v + r, -body.mass * g[r]);
      for (int c = r; c < 3; ++c) builder_.add_quadratic(v + 3 + r, v + 3 + c, inertia(r, c));
    }
  }

  // Adds sign · (a + α × r) of `body` at `point` to rows row..row+2, or nothing
  // for a body without variables (static and animated bodies: a = α = 0).
  auto add_point_acceleration = [&](int row, int body, const Vec3& point, double sign) {
    const int v = bodies_.variable(body);
    if (v < 0) return;
    const Mat3 lever = cross_matrix(point - world.bodies[static_cast<size_t>(body)].x);
    for (int k = 0; k < 3; ++k) {
      builder_.add_coefficient(row + k, v + k, sign);
      // α × r = −[r]× α
      for (int c = 0; c < 3; ++c) builder_.add_coefficient(row + k, v + 3 + c, -sign * lever(k, c));
    }
  };

  contact_var_.clear();
  cone_row_.clear();
  blocks_.clear();
  for (size_t i = 0; i < contacts.size(); ++i) {
    const collision::Contact& c = contacts[i];
    const int av = builder_.add_variable();
    builder_.add_variable();
    builder_.add_variable();
    contact_var_.push_back(av);
    // (21): a(q) − (B's point acceleration) + (A's) = 0.
    const int row = builder_.add_row(0.0, 0.0);
    builder_.add_row(0.0, 0.0);
    builder_.add_row(0.0, 0.0);
    for (int k = 0; k < 3; ++k) builder_.add_coefficient(row + k, av + k, 1.0);
    add_point_acceleration(row, c.body_b, c.point, -1.0);
    add_point_acceleration(row, c.body_a, c.point, 1.0);

    const double mu = friction_[i];
    cone_row_.push_back(mu > 0.0 ? builder_.num_rows() : -1);
    if (mu > 0.0) {
      for (int h = 0; h < 8; ++h) {
        const Vec3 side = acceleration_cone_side(c, mu, h);
        const int cone = builder_.add_row(side.dot(tips_[i]), qp::kInfinity);
        for (int k = 0; k < 3; ++k) builder_.add_coefficient(cone, av + k, side[k]);
      }
    } else {
      const int cone = builder_.add_row(0.0, qp::kInfinity);  // (22)
      for (int k = 0; k < 3; ++k) builder_.add_coefficient(cone, av + k, c.n[k]);
    }
    blocks_.push_back({av, 3, row, builder_.num_rows() - row});
  }

  // Joints: (a_b + α_b × r_b + extra_b) − (a_a + α_a × r_a + extra_a) = 0.
  for (const Joint& j : joints_) {
    const Body& a = world.bodies[static_cast<size_t>(j.body_a)];
    const Vec3 point = a.x + a.q * j.anchor_a;
    Vec3 known = -velocity_product_terms(a, point);
    if (j.body_b >= 0) known += velocity_product_terms(world.bodies[static_cast<size_t>(j.body_b)], point);
    const int row = builder_.add_row(-known.x(), -known.x());
    builder_.add_row(-known.y(), -known.y());
    builder_.add_row(-known.z(), -known.z());
    add_point_acceleration(row, j.body_b, point, 1.0);
    add_point_acceleration(row, j.body_a, point, -1.0);
  }
  builder_.build(problem_);
}

AccelerationUpdateStats AccelerationUpdate::apply(World& world, std::span<const collision::Contact> contacts) {
  for (Body& b : world.bodies) {
    if (!b.is_dynamic()) continue;
    b.a = world.settings.gravity;
    b.alpha = Vec3::Zero();
  }
  return solve(world, contacts, world.joints);
}

AccelerationUpdateStats AccelerationUpdate::apply(World& world, std::span<const collision::Contact> contacts,
                                                  std::span<const Joint> joints, std::span<const int> bodies) {
  for (int i : bodies) {
    Body& b = world.bodies[static_cast<size_t>(i)];
    b.a = world.settings.gravity;
    b.alpha = Vec3::Zero();
  }
  return solve(world, contacts, joints);
}

AccelerationUpdateStats AccelerationUpdate::solve(World& world, std::span<const collision::Contact> all_contacts,
                                                  std::span<const Joint> joints) {
  const auto start = std::chrono::steady_clock::now();
  AccelerationUpdateStats stats;
  const double dt = world.settings.frame_time;
  joints_ = joints;
  // Only static contacts (v⁺ = 0) carry forces (section 3.2.2). A receding
  // contact that kept its cone would be held back to halt within the frame
  // (its tip below): the body would rise by ½ v⁺ Δt at no cost of kinetic
  // energy, and a slowly receding body would gain energy every frame.
  static_contacts_.clear();
  for (const collision::Contact& c : all_contacts) {
    if (c.n.dot(relative_contact_velocity(world, c)) <= kStaticVelocity) static_contacts_.push_back(c);
  }
  const std::span<const collision::Contact> contacts = static_contacts_;
  bodies_.collect(world, contacts, joints_);
  contact_accel_.assign(contacts.size(), Vec3::Zero());
  if (bodies_.bodies().empty()) return stats;

  // Tips: the relative acceleration that halts each contact in one frame.
  tips_.resize(contacts.size());
  friction_.resize(contacts.size());
  visible_move_.resize(contacts.size());
  for (size_t i = 0; i < contacts.size(); ++i) {
    const collision::Contact& c = contacts[i];
    tips_[i] = -relative_contact_velocity(world, c) / dt;
    const Body& any_a = world.bodies[static_cast<size_t>(c.body_a >= 0 ? c.body_a : c.body_b)];
    const Body& any_b = world.bodies[static_cast<size_t>(c.body_b >= 0 ? c.body_b : c.body_a)];
    friction_[i] = combined_friction(world.material_of(any_a), world.material_of(any_b));
    visible_move_[i] = world.settings.solver.overlap_tolerance * smaller_diameter(world, c) / (dt * dt);
  }

  // The cone iteration. The problem is built once: between solves only the
  // lower bounds side·â(q) of the cone rows of moved tips change, so they
  // are rewritten in place and the QP layer keeps its symbolic analysis.
  // Each re-solve starts from the previous solution (the warm start cuts the
  // interior-point iterations by about a quarter here). The iteration stops
  // when no side case is left, or when no tip moved by more than what one
  // frame can show: a tip move Δ changes its contact's acceleration by about
  // Δ, and the point's path over the frame by ½ Δ Δt²; the moves still to
  // come add up to at most ρ/(1 − ρ) ≈ 2.3 Δ (ρ ≤ 0.7 per solve, traced in
  // the Stack), so a move below overlap tolerance × diameter / Δt² leaves
  // every contact point within about the overlap tolerance of where the
  // converged iteration puts it, and a contact left on its cone's side
  // lifted (μ times its tangential error) by μ times that. Nor below
  // the tolerance of the tight/slack test, which no smaller move can pass
  // (docs/contact-response.md).
  const int iterations = std::max(1, world.settings.solver.acceleration_iterations);
  qp::Result& result = result_;
  qp::Result& solved_result = solved_result_;  // this call's only once `solved`
  bool solved = false;
  build(world, contacts);
  StageQpOptions options;
  options.stage = QpStage::kAcceleration;
  options.pairs = static_cast<int>(contacts.size());
  // The joint correction's call (no contacts) neither uses nor replaces the memory.
  const bool remembers = world.settings.solver.warm_start_frames && !contacts.empty();
  const bool guessed = remembers && memory_.backoff.should_try() &&
                       memory_.recall(world, contacts, blocks_, problem_.num_variables(), problem_.num_constraints(),
                                      guess_x_, guess_y_, guess_z_) > 0;
  if (guessed) {
    // A resting contact sits at its tip with all eight cone rows tight:
    // its remembered force goes on three of them (friction_cone.h), and
    // the guessed a(q) just inside its cone, so that polish_guess reads the
    // rows by their multipliers alone, not by the rounding of a slack of 0.
    for (size_t i = 0; i < contacts.size(); ++i) {
      if (cone_row_[i] < 0) continue;
      const double inside = kTightTolerance * (tips_[i].norm() + world.settings.gravity.norm());
      guess_x_.segment<3>(contact_var_[i]) = tips_[i] + inside * contacts[i].n;
      double weight[8];
      for (int h = 0; h < 8; ++h) weight[h] = guess_y_[cone_row_[i] + h];
      if (!sparsify_octagon_weights(weight)) continue;
      for (int h = 0; h < 8; ++h) guess_y_[cone_row_[i] + h] = weight[h];
    }
    options.guess_x = &guess_x_;
    options.guess_y = &guess_y_;
    options.guess_z = &guess_z_;
  }
  for (int it = 0; it < iterations; ++it) {
    if (it > 0) {
      options.guess_x = options.guess_y = options.guess_z = nullptr;
      options.warm_x = &solved_result.x;
      options.warm_y = &solved_result.y;
      options.warm_z = &solved_result.z;
    }
    // Rather than leave the bodies in free fall, the chain ends with the
    // reference backend (stage_qp.h).
    stats.qps += solve_stage_qp(*solver_, fallback_, log_, problem_, options, result);
    if (it == 0 && guessed) memory_.backoff.record(guess_taken(result));
    if (stage_failed(result)) {
      ++stats.warnings;
      break;
    }
    solved = true;
    // A swap, not a copy: the vectors change hands without allocating, and
    // the next solve overwrites `result` whole.
    std::swap(solved_result, result);
    for (size_t i = 0; i < contacts.size(); ++i) contact_accel_[i] = solved_result.x.segment<3>(contact_var_[i]);
    // Classify each cone: tip (all rows tight), interior (all slack), or
    // side, whose tip (24) moves under a(q) and whose rows are rewritten for
    // the next solve (unused if the iteration stops here: the problem is
    // built anew by the next call).
    int side_cases = 0;
    bool moved = false;  // a tip moved by more than the stopping rule lets pass
    for (size_t i = 0; i < contacts.size(); ++i) {
      if (friction_[i] <= 0.0) continue;
      const collision::Contact& c = contacts[i];
      const Vec3 d = contact_accel_[i] - tips_[i];
      const double tol = kTightTolerance * (contact_accel_[i].norm() + tips_[i].norm() + world.settings.gravity.norm());
      int tight = 0;
      for (int h = 0; h < 8; ++h) {
        const Vec3 side = acceleration_cone_side(c, friction_[i], h);
        if (side.dot(d) <= tol) ++tight;
      }
      if (tight == 0 || tight == 8) continue;
      ++side_cases;
      const Vec3 move = contact_accel_[i] - c.n.dot(contact_accel_[i]) * c.n - tips_[i];  // (24)
      if (move.norm() > std::max(tol, visible_move_[i])) moved = true;
      tips_[i] += move;
      for (int h = 0; h < 8; ++h) problem_.l[cone_row_[i] + h] = acceleration_cone_side(c, friction_[i], h).dot(tips_[i]);
    }
    stats.side_cases = side_cases;
    if (side_cases == 0 || !moved) break;
  }
  if (solved && remembers) memory_.remember(world, contacts, blocks_, solved_result);
  if (solved) {
    for (int b : bodies_.bodies()) {
      Body& body = world.bodies[static_cast<size_t>(b)];
      const int v = bodies_.variable(b);
      body.a = solved_result.x.segment<3>(v);
      body.alpha = solved_result.x.segment<3>(v + 3);
    }
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace oba
