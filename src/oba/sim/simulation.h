// The frame loop (section 3.2's pseudocode):
//
//   for each frame
//     update positions and find contact points
//     apply impulses
//     calculate new body accelerations
//
// `Simulation::step` advances the world by one frame time Δt. Each stage is
// timed separately into FrameStats. How velocities, accelerations and targets
// connect from one frame to the next is in docs/contact-response.md.
#pragma once

#include <vector>

#include "oba/sim/acceleration_update.h"
#include "oba/sim/frame_stats.h"
#include "oba/sim/momentum_update.h"
#include "oba/sim/position_update.h"
#include "oba/world/world.h"

namespace oba {

class Simulation {
 public:
  // The world must outlive the simulation. The accelerations at the start
  // come from the acceleration QP on the contacts at the start.
  explicit Simulation(World& world);

  FrameStats step();

  const World& world() const { return world_; }
  // The contact points of the last frame, at its final positions.
  const std::vector<collision::Contact>& contacts() const { return contacts_; }
  const PositionUpdate& position_update() const { return position_; }
  // The momentum update's figures of the last frame (kinetic energy before
  // and after the impulses).
  const MomentumUpdateStats& last_momentum() const { return last_momentum_; }

  // Records every QP of every stage from now on into `log` (nullptr: none).
  void set_qp_log(QpLog* log);

  // Drops every cache that carries over between frames, so that the next
  // frame computes what a simulation started from the current world would
  // (what a resumed run does).
  void reset_caches() { position_.reset_caches(); }

 private:
  void apply_scripted_events();
  void move_animated_bodies(double time);
  // Velocity Verlet for bodies linked by joints: their velocities before the
  // impulses take the mean of the accelerations at the old and the new
  // positions (docs/contact-response.md: the pendulum's energy).
  void correct_jointed_velocities(const std::vector<std::pair<Vec3, Vec3>>& before, double dt);

  World& world_;
  PositionUpdate position_;
  MomentumUpdate momentum_;
  AccelerationUpdate acceleration_;
  PositionTargets targets_;
  std::vector<collision::Contact> contacts_;
  MomentumUpdateStats last_momentum_;
  QpLog* log_ = nullptr;
};

}  // namespace oba
