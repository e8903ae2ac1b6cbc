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

Simulation::Simulation(World& world) : world_(world) {
  for (Body& b : world_.bodies) {
    if (b.is_dynamic()) b.a = world_.settings.gravity;
  }
  move_animated_bodies(world_.time);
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

FrameStats Simulation::step() {
  const Clock::time_point start = Clock::now();
  const double dt = world_.settings.frame_time;
  FrameStats stats;
  apply_scripted_events();

  // Update positions. Until the position update lands every dynamic body
  // simply reaches its Newtonian target.
  const Clock::time_point position_start = Clock::now();
  for (Body& b : world_.bodies) {
    if (b.is_dynamic()) advance_free_flight(b, dt);
  }
  move_animated_bodies(world_.time + dt);
  stats.position_seconds = seconds_since(position_start);

  world_.frame += 1;
  world_.time = world_.frame * dt;  // no drift from summing Δt
  stats.frame = world_.frame;
  stats.time = world_.time;
  stats.kinetic_energy = world_.kinetic_energy();
  stats.potential_energy = world_.potential_energy();
  stats.seconds = seconds_since(start);
  return stats;
}

}  // namespace oba
