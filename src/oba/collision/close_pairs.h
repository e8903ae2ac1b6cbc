// Close pairs (section 3.1.1): the broad phase, then the separating plane of
// every candidate, keeping the pairs closer than a threshold or overlapping.
//
// The detector owns the per-pair caches (last simplex, last separating axis)
// so that they survive between the iterations of a position update and
// between frames; a cache is dropped when its pair is neither in the broad
// phase nor asked for through cache() since the previous call.
// After the first calls nothing is allocated unless new pairs appear.
#pragma once

#include <span>
#include <vector>

#include "oba/collision/broad_phase.h"
#include "oba/collision/placed_part.h"
#include "oba/collision/separating_plane.h"
#include "oba/world/world.h"

namespace oba::collision {

struct ClosePair {
  PartPair parts;
  SeparatingPlane plane;
};

// The part `part` of body `body` of `world` at poses[body].
PlacedPart place(const World& world, std::span<const Pose> poses, int body, int part);

class CollisionDetector {
 public:
  // The close pairs of `world` with its bodies at `poses` (one per body):
  // separating plane distance below `close_distance`, or overlapping. Sorted
  // by PartPair; valid until the next call. With `bodies` (increasing), only
  // pairs among those bodies (BroadPhase::find_pairs); with `moving` (one
  // flag per body), only pairs with a flagged body: two bodies at rest skip
  // the narrow phase (sleeping islands, sim/islands.h).
  const std::vector<ClosePair>& find_close_pairs(const World& world, std::span<const Pose> poses,
                                                 double close_distance, std::span<const int> bodies = {},
                                                 std::span<const char> moving = {});
  // The same at the bodies' own poses and the scene's close distance.
  const std::vector<ClosePair>& find_close_pairs(const World& world);

  // Scratch for the narrow-phase calls a caller makes itself.
  NarrowPhaseScratch& scratch() { return scratch_; }
  // The cache of a pair (created cold if unknown), for queries of pairs the
  // caller keeps after they left the broad phase; it survives the next call
  // of find_close_pairs. The reference is valid until the next call of
  // either function.
  PairCache& cache(const PartPair& pair);

  // Drops every pair's cache, so that the next queries start cold as a new
  // detector's would, but keeps the storage (no allocation when the same
  // pairs come back).
  void forget_caches() {
    entries_.clear();
    next_.clear();
  }
  // Values of lend_caches' `owner` other than a detector's index.
  static constexpr int kCannotMove = -1;  // static or animated: takes no side
  static constexpr int kStaysHere = -2;   // its pairs stay in this detector (asleep)
  // The per-pair caches move between detectors, so that what a pair
  // remembers depends on the pair alone, not on which detector (which
  // island's worker) last saw it. `owner` gives per body the detector of
  // `to` that takes its pairs, kCannotMove or kStaysHere. A pair of two
  // bodies of different detectors is dropped: its bodies are beyond reach.
  void lend_caches(std::span<const int> owner, std::span<CollisionDetector* const> to);
  // Takes back every cache of `from` (leaving it none).
  void take_caches(CollisionDetector& from);

 private:
  // Caches sorted by pair: the broad phase's output is sorted too, so each
  // call matches old and new pairs in one linear merge, without hashing.
  struct Entry {
    PartPair pair;
    PairCache cache;
    bool kept = false;  // asked for through cache() since the last call
  };

  BroadPhase broad_;
  std::vector<Entry> entries_, next_;
  std::vector<ClosePair> close_;
  std::vector<Pose> own_poses_;
  NarrowPhaseScratch scratch_;
};

// Two bodies whose parts overlap by more than `tolerance` (metres).
struct Overlap {
  int body_a = -1, body_b = -1;  // body_a < body_b
  int part_a = -1, part_b = -1;  // the deepest pair of their parts
  double depth = 0.0;
};

// Every pair of bodies that may collide (not both static or animated, not
// linked by a joint) whose parts overlap by more than `tolerance` plus
// `relative` times the smaller of the two bodies' diameters: the scene
// loader's check of a start state (scene/overlap_validation.h) and the
// tests' check of every frame. Sorted by bodies.
std::vector<Overlap> find_overlaps(const World& world, double tolerance, double relative = 0.0);

}  // namespace oba::collision
