#include "oba/sim/momentum_update.h"

#include <algorithm>
#include <chrono>

#include "oba/geometry/rotation.h"
#include "oba/sim/stage_qp.h"

namespace oba {
namespace {

// Contacts approaching faster than this count as collisions: resting
// contacts show velocities of rounding size either way.
constexpr double kCollisionVelocity = 1e-9;

// Relative normal velocity (17) of a contact from the bodies' velocities.
double normal_velocity(const World& w, const collision::Contact& c) {
  return c.n.dot(relative_contact_velocity(w, c));
}

double kinetic_energy_of(const World& w, const std::vector<int>& bodies) {
  double e = 0.0;
  for (int b : bodies) e += w.bodies[static_cast<size_t>(b)].kinetic_energy();
  return e;
}

}  // namespace

MomentumUpdate::MomentumUpdate(qp::Backend backend) : solver_(qp::make_solver(backend, stage_qp_settings())) {}

bool MomentumUpdate::build(const World& world, std::span<const collision::Contact> contacts,
                           std::span<const Joint> joints, Bounce bounce) {
  builder_.clear();
  bool bounced = false;
  const std::vector<int>& bodies = bodies_.bodies();
  for (int k = 0; k < bodies_.num_variables(); ++k) builder_.add_variable();

  // Objective: kinetic energy, ½ m|v|² + ½ ωᵀ I ω.
  double mass_scale = 0.0;
  for (int b : bodies) {
    const Body& body = world.bodies[static_cast<size_t>(b)];
    const int v = bodies_.variable(b);
    const Mat3 inertia = body.inertia_world();
    mass_scale = std::max(mass_scale, body.mass);
    for (int r = 0; r < 3; ++r) {
      builder_.add_quadratic(v + r, v + r, body.mass);
      for (int c = r; c < 3; ++c) builder_.add_quadratic(v + 3 + r, v + 3 + c, inertia(r, c));
    }
  }

  // Body rows (18)-(19); their impulse coefficients are added per contact.
  const int first_body_row = builder_.num_rows();
  for (int b : bodies) {
    const Body& body = world.bodies[static_cast<size_t>(b)];
    const int v = bodies_.variable(b);
    const Mat3 inertia = body.inertia_world();
    for (int k = 0; k < 3; ++k) {
      const int row = builder_.add_row(body.p[k], body.p[k]);
      builder_.add_coefficient(row, v + k, body.mass);
    }
    for (int k = 0; k < 3; ++k) {
      const int row = builder_.add_row(body.l[k], body.l[k]);
      for (int c = 0; c < 3; ++c) builder_.add_coefficient(row, v + 3 + c, inertia(k, c));
    }
  }
  auto body_row = [&](int b) { return first_body_row + bodies_.variable(b); };

  // Adds impulse variables j (three, from `jv`) acting at `point`: +j on B, −j on A.
  auto apply_impulse = [&](int body, const Vec3& point, int jv, double sign) {
    const int v = bodies_.variable(body);
    if (v < 0) return;
    const Body& b = world.bodies[static_cast<size_t>(body)];
    const Mat3 lever = cross_matrix(point - b.x);  // r × j = [r]× j
    const int row = body_row(body);
    for (int k = 0; k < 3; ++k) {
      builder_.add_coefficient(row + k, jv + k, -sign);
      for (int c = 0; c < 3; ++c) builder_.add_coefficient(row + 3 + k, jv + c, -sign * lever(k, c));
    }
  };
  // Adds sign · (v + ω × r)·dir of `body` to `row`, or its known value to `known`.
  auto add_point_velocity = [&](int row, int body, const Vec3& point, const Vec3& dir, double sign,
                                double& known) {
    if (body < 0) return;
    const Body& b = world.bodies[static_cast<size_t>(body)];
    const Vec3 r = point - b.x;
    const int v = bodies_.variable(body);
    if (v < 0) {
      known += sign * dir.dot(b.point_velocity(point));
      return;
    }
    const Vec3 lever = r.cross(dir);  // dir·(ω × r) = ω·(r × dir)
    for (int k = 0; k < 3; ++k) {
      builder_.add_coefficient(row, v + k, sign * dir[k]);
      builder_.add_coefficient(row, v + 3 + k, sign * lever[k]);
    }
  };

  impulse_var_.clear();
  blocks_.clear();
  for (size_t i = 0; i < contacts.size(); ++i) {
    const collision::Contact& c = contacts[i];
    const Body* ba = c.body_a >= 0 ? &world.bodies[static_cast<size_t>(c.body_a)] : nullptr;
    const Body* bb = c.body_b >= 0 ? &world.bodies[static_cast<size_t>(c.body_b)] : nullptr;
    const Material& ma = world.material_of(ba != nullptr ? *ba : *bb);
    const Material& mb = world.material_of(bb != nullptr ? *bb : *ba);
    const double mu = bounce == Bounce::kFrictionless ? 0.0 : combined_friction(ma, mb);
    const double vm = v_minus_[i];
    const bool bounces = bounce == Bounce::kRestitution && vm < -world.settings.solver.restitution_threshold;
    const double eps = bounces ? combined_restitution(ma, mb) : 0.0;
    bounced = bounced || eps > 0.0;

    const int jv = builder_.add_variable();
    builder_.add_variable();
    builder_.add_variable();
    impulse_var_.push_back(jv);
    const int first_row = builder_.num_rows();
    const double v_lower = vm >= 0.0 ? 0.0 : -eps * vm;
    const int vplus = builder_.add_variable(bounce == Bounce::kSoft ? -qp::kInfinity : v_lower, qp::kInfinity);
    if (bounce == Bounce::kSoft) {
      // v⁺ + s ≥ bound with s ≥ 0 costing far more than any kinetic energy.
      const int s = builder_.add_variable(0.0, qp::kInfinity, 1e4 * mass_scale);
      builder_.add_quadratic(s, s, 1e6 * mass_scale);
      const int row = builder_.add_row(v_lower, qp::kInfinity);
      builder_.add_coefficient(row, vplus, 1.0);
      builder_.add_coefficient(row, s, 1.0);
    }
    apply_impulse(c.body_b, c.point, jv, 1.0);
    apply_impulse(c.body_a, c.point, jv, -1.0);

    // (17): v⁺ − n·(B's point velocity) + n·(A's) = known parts.
    double known = 0.0;
    const int row = builder_.add_row(0.0, 0.0);
    builder_.add_coefficient(row, vplus, 1.0);
    add_point_velocity(row, c.body_b, c.point, c.n, -1.0, known);
    add_point_velocity(row, c.body_a, c.point, c.n, 1.0, known);
    builder_.set_row_bounds(row, -known, -known);

    // The friction cone (16), or j along n when frictionless.
    if (mu > 0.0) {
      for (int h = 0; h < 8; ++h) {
        const Vec3 u = mu * kCosPiOver8 * c.n + cone_side_direction(c, h);
        const int cone = builder_.add_row(0.0, qp::kInfinity);
        for (int k = 0; k < 3; ++k) builder_.add_coefficient(cone, jv + k, u[k]);
      }
    } else {
      const Vec3 dirs[3] = {c.n, c.nx, c.ny};
      for (int d = 0; d < 3; ++d) {
        const int r = builder_.add_row(0.0, d == 0 ? qp::kInfinity : 0.0);
        for (int k = 0; k < 3; ++k) builder_.add_coefficient(r, jv + k, dirs[d][k]);
      }
    }
    blocks_.push_back({jv, builder_.num_variables() - jv, first_row, builder_.num_rows() - first_row});
  }

  // Joints: an attachment impulse that leaves the common point with zero
  // relative velocity (section 3.3).
  for (const Joint& j : joints) {
    const Body& a = world.bodies[static_cast<size_t>(j.body_a)];
    const Vec3 point = a.x + a.q * j.anchor_a;
    const int jv = builder_.add_variable();
    builder_.add_variable();
    builder_.add_variable();
    apply_impulse(j.body_b, point, jv, 1.0);
    apply_impulse(j.body_a, point, jv, -1.0);
    for (int k = 0; k < 3; ++k) {
      double known = 0.0;
      const int row = builder_.add_row(0.0, 0.0);
      add_point_velocity(row, j.body_b, point, Vec3::Unit(k), 1.0, known);
      add_point_velocity(row, j.body_a, point, Vec3::Unit(k), -1.0, known);
      builder_.set_row_bounds(row, -known, -known);
    }
  }
  builder_.build(problem_);
  return bounced;
}

MomentumUpdateStats MomentumUpdate::apply(World& world, std::span<const collision::Contact> contacts,
                                          std::span<const Joint> joints) {
  const auto start = std::chrono::steady_clock::now();
  MomentumUpdateStats stats;
  impulses_.assign(contacts.size(), Vec3::Zero());
  v_minus_.resize(contacts.size());
  for (size_t i = 0; i < contacts.size(); ++i) {
    v_minus_[i] = normal_velocity(world, contacts[i]);
    if (v_minus_[i] < -kCollisionVelocity) ++stats.collisions;
  }
  bodies_.collect(world, contacts, joints);
  if (bodies_.bodies().empty()) return stats;
  stats.kinetic_before = kinetic_energy_of(world, bodies_.bodies());
  // Below this, a gain of kinetic energy is the QP's rounding on bodies at
  // rest: in a settled pile of 100 cubes the friction solve ends at 1e-14 J
  // where the optimum is 0, and a relative test alone sent every such frame
  // on to the frictionless solve. What this lets through, the frame's
  // energy guard takes back (FrameLoop::limit_group_energy).
  double mass = 0.0;
  for (int b : bodies_.bodies()) mass += world.bodies[static_cast<size_t>(b)].mass;
  const double rounding = 0.5 * mass * kStaticVelocity * kStaticVelocity;

  qp::Result& result = result_;  // every call solves at least once
  StageQpOptions options;
  options.stage = QpStage::kMomentum;
  options.pairs = static_cast<int>(contacts.size());
  const bool remembers = world.settings.solver.warm_start_frames;
  bool bounced = true;
  for (Bounce bounce : {Bounce::kRestitution, Bounce::kPlastic, Bounce::kFrictionless, Bounce::kSoft}) {
    // Without a bounce the plastic QP is the one just solved.
    if (bounce == Bounce::kPlastic && !bounced) continue;
    bounced = build(world, contacts, joints, bounce);
    const bool first = bounce == Bounce::kRestitution;
    const bool guessed = first && remembers && memory_.backoff.should_try() &&
                         memory_.recall(world, contacts, blocks_, problem_.num_variables(),
                                        problem_.num_constraints(), guess_x_, guess_y_, guess_z_) > 0;
    options.guess_x = guessed ? &guess_x_ : nullptr;
    options.guess_y = guessed ? &guess_y_ : nullptr;
    options.guess_z = guessed ? &guess_z_ : nullptr;
    // The reference backend comes before a weaker bounce law (stage_qp.h).
    stats.qps += solve_stage_qp(*solver_, fallback_, log_, problem_, options, result);
    if (guessed) memory_.backoff.record(guess_taken(result));
    if (!stage_failed(result)) {
      // P x into the head of a buffer that only grows: no allocation once it is large enough.
      auto px = qp::grown_head(px_, result.x.size());
      px.noalias() = problem_.P.selfadjointView<Eigen::Upper>() * result.x;
      const double after = 0.5 * result.x.dot(px);
      if (bounce == Bounce::kFrictionless || bounce == Bounce::kSoft ||
          after <= stats.kinetic_before * (1.0 + 1e-12) + rounding) {
        break;
      }
      ++stats.energy_limited;
      continue;
    }
    ++stats.warnings;
  }
  if (remembers) memory_.remember(world, contacts, blocks_, result);
  if (!stage_failed(result)) {
    for (int b : bodies_.bodies()) {
      Body& body = world.bodies[static_cast<size_t>(b)];
      const int v = bodies_.variable(b);
      body.p = body.mass * result.x.segment<3>(v);
      body.l = body.inertia_world() * result.x.segment<3>(v + 3);
    }
    for (size_t i = 0; i < contacts.size(); ++i) {
      impulses_[i] = result.x.segment<3>(impulse_var_[i]);
    }
  }
  stats.kinetic_after = kinetic_energy_of(world, bodies_.bodies());
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace oba
