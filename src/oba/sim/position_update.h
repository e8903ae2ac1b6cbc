// The position update of section 3.1: iterated QPs that move every dynamic
// body as close as possible to its target without overlap (Table 1).
//
//   S ← ∅
//   repeat
//     find current close pairs and add to S
//     for all close pairs P = ⟨A, B, C⟩ ∈ S
//       calculate the separating plane ⟨n, d⟩ for A and B
//       find current critical vertices and add them to C
//     solve QP
//     if infeasible: roll back all body positions
//     else: update the current positions
//   while the QP was infeasible, or critical vertices were added, or the
//         objective changed
//
// Decisions where the paper is silent (docs/position-update.md):
// - "Close" and the critical slab look ahead: a pair is close when its gap is
//   below close_distance plus how much closer its two bodies may still come
//   on their way to their targets (their relative displacement plus their
//   rotation sweeps), and the slab widens by the same amount, so that a body
//   falling fast onto another already has its lower vertices constrained
//   in the first QP instead of learning them after passing through.
// - The loop stops at the first iteration whose fresh geometry shows: the
//   last QP feasible, no critical vertex added, every close pair overlapping
//   by at most the tolerance, and the objective changed by less than
//   improvement_tolerance (relative) since the previous iteration. It gives up
//   after max_position_iterations QPs, restoring the least-overlapping
//   iterate and counting a warning.
// - A QP the solver leaves unsolved (iteration limit, numerical failure)
//   after the stage-QP driver's retries is not infeasible: the loop steps
//   to the solver's last iterate if that is feasible, else stops where it
//   is, with a warning; it never rolls back or goes elastic for it.
// - Rollback (after a proven infeasibility, and the same QP without its turn
//   margins) pops one iterate; an infeasible QP at the run's starting
//   positions (when animated bodies moved into others, or where a merged
//   island starts overlapping: docs/frame-loop.md) switches
//   to the elastic QP, which trades overlap for distance at a steep price
//   and always has a solution: a crushed body survives, overlapping as
//   little as the QP can make it, with a warning.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "oba/collision/close_pairs.h"
#include "oba/collision/contact_points.h"
#include "oba/collision/critical_vertices.h"
#include "oba/qp/solver.h"
#include "oba/sim/close_pair.h"
#include "oba/sim/pair_warm_start.h"
#include "oba/sim/position_qp.h"
#include "oba/sim/qp_log.h"
#include "oba/world/world.h"

namespace oba {

// How far a body may still move before it reaches its target (the
// look-ahead of the close-pair search, docs/position-update.md).
struct BodyReach {
  Vec3 shift = Vec3::Zero();  // translation to the target
  double sweep = 0.0;         // farthest point's travel under the remaining rotation
};

// The reach of body b towards `target` (none for a body that cannot move,
// or without look-ahead).
BodyReach reach_of(const World& world, const Body& b, const Pose& target);
// How much closer two bodies of reach a and b may come across a separating
// plane of normal n (from A to B).
double pair_reach(const BodyReach& a, const BodyReach& b, const Vec3& n);

struct PositionUpdateStats {
  int close_pairs = 0;
  int critical_vertices = 0;
  int qps = 0;         // QPs solved, a Clp retry included (stage_qp.h)
  int rollbacks = 0;
  int iterations = 0;  // steps of the loop: QPs not counting retries
  int warnings = 0;          // iteration cap hit, elastic fallback, solver trouble
  bool hit_iteration_cap = false;
  bool elastic = false;
  // The final poses overlap beyond the tolerance, or leave a joint open
  // beyond its tolerance: only after the iteration cap, a failed elastic QP
  // or an unsolved QP, from a start that was so already.
  bool overlap_left = false;
  double max_overlap = 0.0;  // deepest remaining overlap over the close pairs, m
  double objective = 0.0;    // (5) or (6) at the final positions
};

class PositionUpdate {
 public:
  explicit PositionUpdate(qp::Backend backend);
  // With a solver of the caller's (tests force infeasible QPs this way),
  // and optionally the fallback for QPs it leaves unsolved (null: Clp,
  // stage_qp.h's fallback_solver).
  explicit PositionUpdate(std::unique_ptr<qp::Solver> solver, std::unique_ptr<qp::Solver> fallback = nullptr);
  ~PositionUpdate();
  PositionUpdate(PositionUpdate&&) noexcept;
  PositionUpdate& operator=(PositionUpdate&&) noexcept;

  // Moves the dynamic bodies of `world` from their current poses towards
  // `targets` (one pose per body; only dynamic bodies' are read).
  PositionUpdateStats run(World& world, const PositionTargets& targets);
  // The same for one island (sim/islands.h): moves only its dynamic `bodies`
  // (increasing), with the rows of its `joints`, against the bodies that
  // cannot move; no other body's state is read, so islands may run at once.
  PositionUpdateStats run(World& world, const PositionTargets& targets, std::span<const int> bodies,
                          std::span<const Joint> joints);

  // Records every QP solved from now on into `log` (nullptr: none).
  void set_log(QpLog* log) { log_ = log; }

  // Forgets what the narrow phase remembers between frames (witness
  // simplices, separating axes) and the last frame's multipliers, as a
  // fresh simulation would have it.
  void reset_caches() {
    detector_.forget_caches();
    memory_.clear();
  }
  // The narrow phase's per-pair caches, lent to and taken back from an
  // island's update (CollisionDetector::lend_caches).
  collision::CollisionDetector& detector() { return detector_; }

  // The close pairs S of the last run with their planes at the final positions.
  const std::vector<ClosePair>& close_pairs() const { return pairs_; }

  // The contact points of the last run's final positions (section 3.2).
  const std::vector<collision::Contact>& find_contacts(const World& world);

  // The close pairs and contact points of the world as it stands, without
  // moving anything (the start of a simulation).
  const std::vector<collision::Contact>& find_current_contacts(const World& world);

  // The objective (5) or (6) of the bodies' current poses against `targets`.
  static double objective(const World& world, const PositionTargets& targets);
  // The same over `bodies` only.
  static double objective(const World& world, const PositionTargets& targets, std::span<const int> bodies);

 private:
  // Finds close pairs, recomputes every plane and grows C; returns the
  // number of critical vertices added and sets the deepest overlap.
  int detect(const World& world, const std::vector<BodyReach>& reach, double& max_overlap);
  void apply_step(World& world, const PositionTargets& targets, Eigen::Ref<const Eigen::VectorXd> x);

  // The steps of run, the loop of Table 1, on its state (loop_, kept from
  // run to run so that its vectors keep their capacity).
  struct Loop;
  // Each body's reach towards its target, then detect: returns the critical vertices added.
  int find_pairs(const World& world, const PositionTargets& targets, Loop& loop);
  // Keeps the current iterate if it overlaps least so far.
  void remember_best(const World& world, double objective_now, Loop& loop) const;
  // The stopping rule: feasible, no new critical vertex, no overlap, and the objective unchanged.
  static bool has_converged(const Loop& loop, int added, double objective_now, double improvement_tolerance);
  // The QP of problem_: from the last QP's active set (within the frame, or
  // the last frame's for the first QP), or by the stage-QP driver.
  void solve_step(const SolverSettings& settings, Loop& loop, qp::Result& result);
  // Moves the bodies by a solved QP's step and keeps `result` as the last QP (swapped in: no copy).
  void take_step(World& world, const PositionTargets& targets, qp::Result& result, double objective_now,
                 Loop& loop);
  // After an unsolved QP (an iteration limit or a numerical failure, which
  // prove nothing about feasibility): whether the solver's last iterate
  // meets every row to the QP layer's default accuracy, so that the loop
  // may step to it and go on from the fresh geometry it finds there.
  // Otherwise the loop stops at the current iterate, its last feasible one.
  static bool feasible_point(const qp::Problem& problem, const qp::Result& result);
  // After an infeasible QP built with margins (of the last step's turns and
  // tilts, PositionQp): turns them off, to solve again at the same iterate;
  // false when there were none.
  bool drop_margins(Loop& loop);
  // After an infeasible QP: back one iterate, or on to the elastic QP; false when even that failed.
  bool roll_back(World& world, Loop& loop) const;
  // After the loop: the best iterate if it stopped at its cap, and the statistics.
  PositionUpdateStats finish(World& world, const PositionTargets& targets, bool converged, Loop& loop);
  // Empties S (pairs_ and its index), keeping the pairs' storage for the next ones.
  void clear_pairs();
  // The index in pairs_ of the pair of `parts`, or -1.
  int find_pair(const collision::PartPair& parts) const;
  // Appends a pair of S for `parts` (its critical sets empty), from the spare storage when there is some.
  ClosePair& add_pair(const collision::PartPair& parts);

  std::unique_ptr<qp::Solver> solver_;
  std::unique_ptr<qp::Solver> fallback_;  // stage_qp.h's fallback_solver, made on first need
  collision::CollisionDetector detector_;
  collision::CriticalVertices critical_scratch_;
  collision::ContactScratch contact_scratch_;
  PositionQp qp_builder_;
  qp::Problem problem_;
  std::vector<ClosePair> pairs_;  // S, in order of discovery
  // The indices of pairs_ sorted by parts, for find_pair; the pairs added by
  // the running detect are merged in at its end (new_pairs_, merged_).
  std::vector<int> index_, new_pairs_, merged_;
  std::vector<ClosePair> spare_pairs_;  // cleared pairs whose critical sets keep their storage
  std::vector<char> seen_;              // per pair of S: found by the broad phase in this detect
  std::vector<BodyReach> no_reach_;     // find_current_contacts: no look-ahead
  std::unique_ptr<Loop> loop_;
  std::vector<Pose> poses_;  // per body; only those of scope_ (and of pairs_) are set
  // The run's dynamic bodies, its joints and the bodies of its broad phase
  // (those plus the ones that cannot move; empty: all).
  std::span<const int> bodies_;
  std::span<const Joint> joints_;
  std::vector<int> scope_, all_bodies_;
  std::vector<collision::Contact> contacts_;
  PairWarmStart memory_;  // the last frame's last QP, for the next frame's first
  QpLog* log_ = nullptr;
};

}  // namespace oba
