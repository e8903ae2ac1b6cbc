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

#include <array>
#include <vector>

#include "oba/sim/acceleration_update.h"
#include "oba/sim/frame_stats.h"
#include "oba/sim/momentum_update.h"
#include "oba/sim/position_update.h"
#include "oba/sim/retroactive_detection.h"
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
  // The hybrid's retroactive detection (section 3.5); its collisions are
  // those of the last frame (none when c_max = 0).
  const RetroactiveDetection& retroactive_detection() const { return retroactive_; }
  // The momentum update's figures of the last frame (kinetic energy before
  // and after the impulses).
  const MomentumUpdateStats& last_momentum() const { return last_momentum_; }

  // Records every QP of every stage from now on into `log` (nullptr: none).
  void set_qp_log(QpLog* log);

  // Drops every cache that carries over between frames, so that the next
  // frame computes what a simulation started from the current world would
  // (what a resumed run does).
  void reset_caches() {
    position_.reset_caches();
    momentum_.reset_warm_start();
    acceleration_.reset_warm_start();
    retroactive_.reset();
  }

 private:
  void apply_scripted_events();
  void move_animated_bodies(double time);
  // Velocity Verlet for bodies linked by joints: their velocities before the
  // impulses take the mean of the accelerations at the old and the new
  // positions (docs/contact-response.md: the pendulum's energy).
  // Returns the statistics of its acceleration QP.
  AccelerationUpdateStats correct_jointed_velocities(double dt);
  // Takes from each group of bodies linked by close pairs, contacts or joints the energy
  // that the frame gave it beyond its energy at the frame's start, by
  // scaling the group's velocities (docs/contact-response.md: the energy
  // guard). Returns the number of groups scaled.
  int limit_group_energy();
  int group_of(int body);

  World& world_;
  PositionUpdate position_;
  RetroactiveDetection retroactive_;
  MomentumUpdate momentum_;
  AccelerationUpdate acceleration_;
  PositionTargets targets_;
  std::vector<std::pair<Vec3, Vec3>> accelerations_before_;  // per body: a, α at the frame's start
  std::vector<double> energy_before_;  // per body: kinetic plus potential energy at the frame's start
  std::vector<int> group_;             // union-find forest of the groups linked by contacts and joints
  std::vector<char> exempt_, linked_;  // per body (per root: per group) for limit_group_energy
  std::vector<std::array<double, 3>> group_energy_;
  std::vector<collision::Contact> contacts_;
  MomentumUpdateStats last_momentum_;
  QpLog* log_ = nullptr;
};

}  // namespace oba
