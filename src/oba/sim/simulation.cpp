#include "oba/sim/simulation.h"

#include <chrono>

#include "oba/sim/free_flight.h"

namespace oba {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

Simulation::Simulation(World& world)
    : world_(world),
      position_(qp::parse_backend(world.settings.solver.qp_backend)),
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

void Simulation::correct_jointed_velocities(const std::vector<std::pair<Vec3, Vec3>>& before, double dt) {
  // The accelerations of the linked bodies at the new positions, from the
  // joint rows alone (the contacts are braced by the momentum update next).
  acceleration_.apply(world_, {});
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
}

FrameStats Simulation::step() {
  const Clock::time_point start = Clock::now();
  const double dt = world_.settings.frame_time;
  FrameStats stats;
  if (log_ != nullptr) log_->frame = world_.frame + 1;
  apply_scripted_events();

  // Targets: where free flight takes each dynamic body (section 3.1); the
  // momenta at the end of that flight are the velocities before impulses.
  const Clock::time_point position_start = Clock::now();
  std::vector<std::pair<Vec3, Vec3>> accelerations_before;
  targets_.pose.resize(world_.bodies.size());
  accelerations_before.resize(world_.bodies.size());
  for (size_t i = 0; i < world_.bodies.size(); ++i) {
    Body& b = world_.bodies[i];
    targets_.pose[i] = b.pose();
    accelerations_before[i] = {b.a, b.alpha};
    if (!b.is_dynamic()) continue;
    targets_.pose[i] = free_flight_target(b, dt);
    const Mat3 inertia = b.inertia_world();
    b.p += b.mass * dt * b.a;
    b.l += dt * (inertia * b.alpha);
  }
  move_animated_bodies(world_.time + dt);

  // Update positions and find contact points.
  const PositionUpdateStats position = position_.run(world_, targets_);
  contacts_ = position_.find_contacts(world_);
  stats.position_seconds = seconds_since(position_start);

  if (!world_.joints.empty()) correct_jointed_velocities(accelerations_before, dt);

  // Apply impulses, then calculate new body accelerations.
  const MomentumUpdateStats momentum = momentum_.apply(world_, contacts_);
  last_momentum_ = momentum;
  const AccelerationUpdateStats acceleration = acceleration_.apply(world_, contacts_);

  world_.frame += 1;
  world_.time = world_.frame * dt;  // no drift from summing Δt
  stats.frame = world_.frame;
  stats.time = world_.time;
  stats.close_pairs = position.close_pairs;
  stats.critical_vertices = position.critical_vertices;
  stats.collisions = momentum.collisions;
  stats.contacts = static_cast<int>(contacts_.size());
  stats.qps = position.qps + momentum.qps + acceleration.qps;
  stats.rollbacks = position.rollbacks;
  stats.position_iterations = position.iterations;
  stats.momentum_seconds = momentum.seconds;
  stats.acceleration_seconds = acceleration.seconds;
  stats.warnings = position.warnings + momentum.warnings + acceleration.warnings;
  stats.kinetic_energy = world_.kinetic_energy();
  stats.potential_energy = world_.potential_energy();
  stats.seconds = seconds_since(start);
  return stats;
}

}  // namespace oba
