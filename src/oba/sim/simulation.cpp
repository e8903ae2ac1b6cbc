#include "oba/sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

#include "oba/sim/free_flight.h"
#include "oba/world/state_hash.h"

namespace oba {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Kinetic plus potential energy of a dynamic body (zero for the others).
double body_energy(const World& w, const Body& b) {
  return b.is_dynamic() ? b.kinetic_energy() - b.mass * w.settings.gravity.dot(b.x) : 0.0;
}

}  // namespace

Simulation::Simulation(World& world)
    : world_(world),
      position_(qp::parse_backend(world.settings.solver.qp_backend)),
      retroactive_(qp::parse_backend(world.settings.solver.qp_backend)),
      momentum_(qp::parse_backend(world.settings.solver.qp_backend)),
      acceleration_(qp::parse_backend(world.settings.solver.qp_backend)) {
  move_animated_bodies(world_.time);
  // The accelerations at the start come from the contacts at the start, as
  // every later frame's do: a box resting on an incline must not take one
  // frame of free fall (and slide a millimetre) before its contacts brace it.
  contacts_ = position_.find_current_contacts(world_);
  acceleration_.apply(world_, contacts_);
}

void Simulation::set_qp_log(QpLog* log) {
  log_ = log;
  position_.set_log(log);
  retroactive_.set_log(log);
  momentum_.set_log(log);
  acceleration_.set_log(log);
}

void Simulation::apply_scripted_events() {
  for (const BlastEvent& e : world_.events) {
    if (e.frame != world_.frame) continue;
    for (Body& b : world_.bodies) {
      if (!b.is_dynamic()) continue;
      const Vec3 away = b.x - e.center;
      const double r = away.norm();
      if (r >= e.radius || r == 0.0) continue;
      b.p += e.impulse * (1.0 - r / e.radius) * away / r;
    }
  }
}

void Simulation::move_animated_bodies(double time) {
  for (Body& b : world_.bodies) {
    if (b.kind != BodyKind::kAnimated) continue;
    const PathSample s = world_.paths[static_cast<size_t>(b.path)].sample(time);
    b.x = s.pose.position;
    b.q = s.pose.orientation;
    b.kinematic_v = s.velocity;
    b.kinematic_omega = s.angular_velocity;
  }
}

AccelerationUpdateStats Simulation::correct_jointed_velocities(double dt) {
  const std::vector<std::pair<Vec3, Vec3>>& before = accelerations_before_;
  // The accelerations of the linked bodies at the new positions, from the
  // joint rows alone (the contacts are braced by the momentum update next).
  const AccelerationUpdateStats joint_stats = acceleration_.apply(world_, {});
  for (size_t i = 0; i < world_.bodies.size(); ++i) {
    Body& b = world_.bodies[i];
    if (!b.is_dynamic()) continue;
    if (acceleration_.in_last_qp(static_cast<int>(i))) {
      // v⁻ = v + ½ (a_old + a_new) Δt instead of v + a_old Δt.
      b.p += 0.5 * dt * b.mass * (b.a - before[i].first);
      b.l += 0.5 * dt * (b.inertia_world() * (b.alpha - before[i].second));
    }
    b.a = before[i].first;
    b.alpha = before[i].second;
  }
  return joint_stats;
}

int Simulation::group_of(int body) {
  int root = body;
  while (group_[static_cast<size_t>(root)] != root) root = group_[static_cast<size_t>(root)];
  while (group_[static_cast<size_t>(body)] != root) {
    const int next = group_[static_cast<size_t>(body)];
    group_[static_cast<size_t>(body)] = root;
    body = next;
  }
  return root;
}

int Simulation::limit_group_energy() {
  const size_t n = world_.bodies.size();
  group_.resize(n);
  for (size_t i = 0; i < n; ++i) group_[i] = static_cast<int>(i);
  // Linked only through dynamic bodies: a floor does not join the bodies on
  // it. A group touching an animated body is exempt, since the animator's
  // path may do work on it.
  exempt_.assign(n, 0);
  linked_.assign(n, 0);
  auto link = [&](int a, int b) {
    const bool da = a >= 0 && world_.bodies[static_cast<size_t>(a)].is_dynamic();
    const bool db = b >= 0 && world_.bodies[static_cast<size_t>(b)].is_dynamic();
    if (da && db) group_[static_cast<size_t>(group_of(a))] = group_of(b);
    for (auto [self, other, dynamic] : {std::tuple{a, b, da}, std::tuple{b, a, db}}) {
      if (!dynamic) continue;
      linked_[static_cast<size_t>(self)] = 1;
      if (other >= 0 && world_.bodies[static_cast<size_t>(other)].kind == BodyKind::kAnimated) {
        exempt_[static_cast<size_t>(self)] = 1;
      }
    }
  };
  // The position update moved the bodies of its close pairs, touching or not
  // at the end; the impulses and forces act through the contacts.
  for (const ClosePair& p : position_.close_pairs()) link(p.parts.body_a, p.parts.body_b);
  for (const collision::Contact& c : contacts_) link(c.body_a, c.body_b);
  for (const Joint& j : world_.joints) link(j.body_a, j.body_b);

  // Per group: energy at the start, now, and kinetic energy now.
  group_energy_.assign(n, {0.0, 0.0, 0.0});
  for (size_t i = 0; i < n; ++i) {
    if (!linked_[i]) continue;
    const size_t g = static_cast<size_t>(group_of(static_cast<int>(i)));
    if (exempt_[i]) exempt_[g] = 1;
    const Body& b = world_.bodies[i];
    group_energy_[g][0] += energy_before_[i];
    group_energy_[g][1] += body_energy(world_, b);
    group_energy_[g][2] += b.kinetic_energy();
  }
  int scaled = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!linked_[i]) continue;
    const size_t g = static_cast<size_t>(group_of(static_cast<int>(i)));
    const auto [before, now, kinetic] = group_energy_[g];
    if (exempt_[g] || now <= before || kinetic <= 0.0) continue;
    // ½ s² Σ m v² loses exactly the excess (all of the kinetic energy when
    // the excess is larger: the rest is potential energy that the
    // positions gave, which velocities cannot take back).
    const double s = std::sqrt(std::max(0.0, kinetic - (now - before)) / kinetic);
    Body& b = world_.bodies[i];
    b.p *= s;
    b.l *= s;
    if (g == i) ++scaled;
  }
  return scaled;
}

FrameStats Simulation::step() {
  const Clock::time_point start = Clock::now();
  const double dt = world_.settings.frame_time;
  FrameStats stats;
  if (log_ != nullptr) log_->frame = world_.frame + 1;
  apply_scripted_events();

  // Targets: where free flight takes each dynamic body (section 3.1), or,
  // in the hybrid, where retroactive detection does (section 3.5); the
  // momenta at the end of that flight are the velocities before impulses.
  const Clock::time_point position_start = Clock::now();
  const bool hybrid = world_.settings.solver.hybrid_max_collisions > 0;
  targets_.pose.resize(world_.bodies.size());
  accelerations_before_.resize(world_.bodies.size());
  energy_before_.resize(world_.bodies.size());
  for (size_t i = 0; i < world_.bodies.size(); ++i) {
    Body& b = world_.bodies[i];
    energy_before_[i] = body_energy(world_, b);
    targets_.pose[i] = b.pose();
    accelerations_before_[i] = {b.a, b.alpha};
    if (!b.is_dynamic() || hybrid) continue;
    targets_.pose[i] = free_flight_target(b, dt);
    const Mat3 inertia = b.inertia_world();
    b.p += b.mass * dt * b.a;
    b.l += dt * (inertia * b.alpha);
  }
  if (hybrid) {
    const RetroactiveStats rd = retroactive_.run(world_, dt, targets_);
    stats.rd_events = rd.events;
    stats.rd_seconds = rd.seconds;
    stats.warnings += rd.warnings;
    stats.qps += rd.qps;
  }
  move_animated_bodies(world_.time + dt);

  // Update positions and find contact points.
  const PositionUpdateStats position = position_.run(world_, targets_);
  contacts_ = position_.find_contacts(world_);
  stats.position_seconds = seconds_since(position_start) - stats.rd_seconds;

  // The joint correction's QP counts with the acceleration stage's.
  const AccelerationUpdateStats joint = world_.joints.empty() ? AccelerationUpdateStats{}
                                                              : correct_jointed_velocities(dt);

  // Apply impulses, then calculate new body accelerations.
  const MomentumUpdateStats momentum = momentum_.apply(world_, contacts_);
  last_momentum_ = momentum;
  stats.energy_limited = limit_group_energy();
  const AccelerationUpdateStats acceleration = acceleration_.apply(world_, contacts_);

  world_.frame += 1;
  world_.time = world_.frame * dt;  // no drift from summing Δt
  stats.frame = world_.frame;
  stats.time = world_.time;
  stats.close_pairs = position.close_pairs;
  stats.critical_vertices = position.critical_vertices;
  stats.collisions = momentum.collisions;
  stats.contacts = static_cast<int>(contacts_.size());
  stats.qps += position.qps + momentum.qps + joint.qps + acceleration.qps;
  stats.rollbacks = position.rollbacks;
  stats.position_iterations = position.iterations;
  stats.momentum_seconds = momentum.seconds;
  stats.acceleration_seconds = joint.seconds + acceleration.seconds;
  stats.warnings += position.warnings + momentum.warnings + joint.warnings + acceleration.warnings;
  stats.kinetic_energy = world_.kinetic_energy();
  stats.potential_energy = world_.potential_energy();
  stats.state_hash = state_hash(world_);
  stats.seconds = seconds_since(start);
  return stats;
}

}  // namespace oba
