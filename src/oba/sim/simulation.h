// The frame loop (section 3.2's pseudocode):
//
//   for each frame
//     update positions and find contact points
//     apply impulses
//     calculate new body accelerations
//
// `Simulation::step` advances the world by one frame time Δt. Each stage is
// timed separately into FrameStats.
#pragma once

#include "oba/sim/frame_stats.h"
#include "oba/world/world.h"

namespace oba {

class Simulation {
 public:
  // The world must outlive the simulation. Accelerations start as gravity.
  explicit Simulation(World& world);

  FrameStats step();

  const World& world() const { return world_; }

 private:
  void apply_scripted_events();
  void move_animated_bodies(double time);

  World& world_;
};

}  // namespace oba
