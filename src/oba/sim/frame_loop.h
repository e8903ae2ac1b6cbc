// The frame loop (section 3.2's pseudocode):
//
//   for each frame
//     update positions and find contact points
//     apply impulses
//     calculate new body accelerations
//
// `FrameLoop::step` advances the world by one frame time Δt. Each stage is
// timed separately into FrameStats. How velocities, accelerations and targets
// connect from one frame to the next is in docs/contact-response.md.
//
// The stages run per island (islands.h), on as many threads as
// SolverSettings::threads, each island with its own stage objects; islands
// whose bodies came within reach of each other during the position loop are
// merged and solved again from the poses they reached; islands at rest
// sleep (docs/frame-loop.md).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "oba/sim/acceleration_update.h"
#include "oba/sim/frame_stats.h"
#include "oba/sim/islands.h"
#include "oba/sim/momentum_update.h"
#include "oba/sim/position_update.h"
#include "oba/sim/retroactive_detection.h"
#include "oba/world/world.h"

namespace oba {

class FrameLoop {
 public:
  // The world must outlive the simulation. The accelerations at the start
  // come from the acceleration QP on the contacts at the start.
  explicit FrameLoop(World& world);
  ~FrameLoop();

  FrameStats step();

  // Whether dynamic body b is asleep (docs/frame-loop.md: sleeping).
  bool asleep(int body) const {
    const size_t i = static_cast<size_t>(body);
    return i < awake_.size() && world_.bodies[i].is_dynamic() && awake_[i] == 0;
  }
  // The threads that solve the islands (SolverSettings::threads, 0 resolved to the cores).
  int threads() const { return threads_; }

  const World& world() const { return world_; }
  // The contact points of the last frame, at its final positions.
  const std::vector<collision::Contact>& contacts() const { return contacts_; }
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
  // (what a resumed run does, after restoring its checkpoint): the contacts
  // are found again, the last frame's multipliers are forgotten and every
  // island wakes.
  void reset_caches();

 private:
  struct Worker;  // the stage objects and results of one island
  struct Pool;    // the threads (a tbb::global_control limit: process-wide, docs/frame-loop.md)

  void apply_scripted_events();
  void move_animated_bodies(double time);
  // Velocity Verlet for bodies linked by joints: their velocities before the
  // impulses take the mean of the accelerations at the old and the new
  // positions (docs/contact-response.md: the pendulum's energy).
  // Returns the statistics of its acceleration QP.
  AccelerationUpdateStats correct_jointed_velocities(Worker& w, const Island& island, double dt);
  // Takes from each group of bodies of the island linked by close pairs, contacts or joints the energy
  // that the frame gave it beyond its energy at the frame's start, by
  // scaling the group's velocities (docs/contact-response.md: the energy
  // guard). Returns the number of groups scaled.
  int limit_group_energy(const Worker& w, const Island& island);

  // The islands of the awake bodies at the frame's start (after the
  // animated bodies moved): sleeping islands within reach of an awake or a
  // moving animated body, or linked to one, wake.
  void build_islands();
  // Every dynamic body awake, none calm.
  void wake_all();
  // Wakes every sleeping body whose group (groups_) holds an awake one.
  void wake_linked_groups();
  // The position update of the islands `which`, each from its bodies' present poses.
  void solve_positions(std::span<const int> which, FrameStats& stats);
  // Merges the islands (and wakes the sleeping ones) that came closer than
  // the close distance during the position updates; returns the islands to
  // solve again (none: the positions are final).
  const std::vector<int>& merge_islands();
  // The targets of the frame (targets_), the velocities at the end of the
  // free flight, and what the frame starts from (energy_before_,
  // accelerations_before_).
  void set_targets(double dt, FrameStats& stats);
  // The position update of every awake island, merging islands that meet.
  void update_positions(FrameStats& stats);
  // The momentum and acceleration stages of island k.
  void respond(int k, double dt);
  // respond() for every island, then the frame's contacts and the stages' figures summed into stats.
  void respond_islands(double dt, FrameStats& stats);
  // Puts to sleep the islands that stayed at rest long enough.
  void update_sleep();
  // A worker from the spares (which forgets its warm starts), or a new one.
  std::unique_ptr<Worker> take_worker();
  // Gives each island of the frame the worker that solved the island of its
  // first body in the last frame, and the others a worker that forgets:
  // what a worker's stages remember between frames (their warm starts) is
  // then its island's alone, so that an island's results do not depend on
  // the other islands, their number or their order.
  void assign_workers();
  // 0, 1, ..., the number of islands - 1 (in all_islands_).
  const std::vector<int>& every_island();
  // Runs fn(k) for each k of `which`, on the threads (in order on one).
  void for_islands(std::span<const int> which, const std::function<void(int)>& fn);

  World& world_;
  PositionUpdate position_;
  RetroactiveDetection retroactive_;
  PositionTargets targets_;
  std::vector<std::pair<Vec3, Vec3>> accelerations_before_;  // per body: a, α at the frame's start
  std::vector<double> energy_before_;  // per body: kinetic plus potential energy at the frame's start
  BodyGroups energy_groups_;           // the groups of limit_group_energy
  std::vector<char> exempt_, linked_;  // per body (per root: per group) for limit_group_energy
  std::vector<std::array<double, 3>> group_energy_;
  std::vector<collision::Contact> contacts_;
  MomentumUpdateStats last_momentum_;
  QpLog* log_ = nullptr;

  // Islands (islands.h) and sleeping.
  int threads_ = 1;
  std::unique_ptr<Pool> pool_;
  std::vector<std::unique_ptr<Worker>> workers_, spare_;  // workers_[k] solves islands_[k]
  std::vector<Island> islands_;
  IslandScratch island_scratch_;
  BodyGroups groups_;
  collision::CollisionDetector links_;  // the island links and merges (its own caches)
  std::vector<char> awake_;             // per body: dynamic and not asleep
  std::vector<char> moving_, wake_, near_animated_, island_awake_;  // per body
  std::vector<char> animated_moving_;  // per body: animated and moving this frame (move_animated_bodies)
  std::vector<int> calm_;               // per body: frames in a row below the sleep speeds
  std::vector<int> owner_;       // per body: its island, kCannotMove or kAsleep (frame_loop.cpp)
  std::vector<int> spare_by_first_;  // per body: the spare worker whose island it was first of, or -1
  // merge_islands' copies of the islands before a merge.
  std::vector<int> owner_before_merge_;
  std::vector<size_t> island_sizes_before_merge_;
  std::vector<std::unique_ptr<Worker>> workers_before_merge_;
  std::vector<int> lend_owner_;  // per body: the island that borrows its pairs' caches (lend_caches)
  std::vector<int> all_islands_, dirty_, restart_;
  std::vector<int> link_scope_;  // the bodies of links_'s broad phase
  std::vector<Pose> poses_, start_poses_;
  std::vector<BodyReach> reach_;
  std::vector<collision::CollisionDetector*> lend_to_;
  std::vector<collision::Contact> previous_contacts_;
};

}  // namespace oba
