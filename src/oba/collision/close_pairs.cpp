#include "oba/collision/close_pairs.h"

#include <algorithm>
#include <iterator>

namespace oba::collision {

PlacedPart place(const World& world, std::span<const Pose> poses, int body, int part) {
  const Body& b = world.bodies[static_cast<size_t>(body)];
  return PlacedPart(world.shape_of(b).parts()[static_cast<size_t>(part)], poses[static_cast<size_t>(body)], body, part);
}

const std::vector<ClosePair>& CollisionDetector::find_close_pairs(const World& world, std::span<const Pose> poses,
                                                                  double close_distance,
                                                                  std::span<const int> bodies,
                                                                  std::span<const char> moving) {
  close_.clear();
  next_.clear();
  size_t old = 0;
  // Old entries before `pair` survive only if the caller kept them.
  const auto carry_until = [&](const PartPair* pair) {
    for (; old < entries_.size() && (pair == nullptr || entries_[old].pair < *pair); ++old) {
      if (entries_[old].kept) next_.push_back(Entry{entries_[old].pair, entries_[old].cache, false});
    }
  };
  for (const PartPair& pair : broad_.find_pairs(world, poses, close_distance, bodies)) {
    carry_until(&pair);
    if (!moving.empty() && moving[static_cast<size_t>(pair.body_a)] == 0 &&
        moving[static_cast<size_t>(pair.body_b)] == 0) {
      // Its cache, if any, stays as it was.
      if (old < entries_.size() && entries_[old].pair == pair) next_.push_back(entries_[old++]);
      continue;
    }
    Entry entry{pair, PairCache{}, false};
    if (old < entries_.size() && entries_[old].pair == pair) entry.cache = entries_[old++].cache;
    const PlacedPart a = place(world, poses, pair.body_a, pair.part_a);
    const PlacedPart b = place(world, poses, pair.body_b, pair.part_b);
    const SeparatingPlane plane = separating_plane(a, b, entry.cache, scratch_);
    if (plane.close(close_distance)) close_.push_back(ClosePair{pair, plane});
    next_.push_back(entry);
  }
  carry_until(nullptr);
  std::swap(entries_, next_);
  return close_;
}

PairCache& CollisionDetector::cache(const PartPair& pair) {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), pair,
                             [](const Entry& e, const PartPair& p) { return e.pair < p; });
  if (it == entries_.end() || it->pair != pair) it = entries_.insert(it, Entry{pair, PairCache{}, false});
  it->kept = true;
  return it->cache;
}

void CollisionDetector::lend_caches(std::span<const int> owner, std::span<CollisionDetector* const> to) {
  next_.clear();
  for (Entry& e : entries_) {
    const int a = owner[static_cast<size_t>(e.pair.body_a)], b = owner[static_cast<size_t>(e.pair.body_b)];
    if (a == kStaysHere || b == kStaysHere) {
      next_.push_back(e);
    } else if (std::max(a, b) >= 0 && (a < 0 || b < 0 || a == b)) {
      // Appended in pair order, each detector's list stays sorted.
      to[static_cast<size_t>(std::max(a, b))]->entries_.push_back(e);
    }
  }
  std::swap(entries_, next_);
}

void CollisionDetector::take_caches(CollisionDetector& from) {
  // Merged through next_, whose storage is kept: std::inplace_merge takes a
  // temporary buffer from the heap at each call.
  next_.clear();
  std::merge(entries_.begin(), entries_.end(), from.entries_.begin(), from.entries_.end(), std::back_inserter(next_),
             [](const Entry& x, const Entry& y) { return x.pair < y.pair; });
  from.entries_.clear();
  std::swap(entries_, next_);
}

const std::vector<ClosePair>& CollisionDetector::find_close_pairs(const World& world) {
  own_poses_.resize(world.bodies.size());
  for (size_t i = 0; i < world.bodies.size(); ++i) own_poses_[i] = world.bodies[i].pose();
  return find_close_pairs(world, own_poses_, world.settings.solver.close_distance);
}

std::vector<Overlap> find_overlaps(const World& world, double tolerance, double relative) {
  std::vector<Pose> poses(world.bodies.size());
  for (size_t i = 0; i < world.bodies.size(); ++i) poses[i] = world.bodies[i].pose();
  BroadPhase broad;
  NarrowPhaseScratch scratch;
  std::vector<Overlap> overlaps;
  for (const PartPair& pair : broad.find_pairs(world, poses, 0.0)) {
    PairCache cache;
    const SeparatingPlane plane = separating_plane(place(world, poses, pair.body_a, pair.part_a),
                                                   place(world, poses, pair.body_b, pair.part_b), cache, scratch);
    const double depth = -plane.distance;
    const double smaller = std::min(world.shape_of(world.bodies[static_cast<size_t>(pair.body_a)]).diameter(),
                                    world.shape_of(world.bodies[static_cast<size_t>(pair.body_b)]).diameter());
    if (depth <= tolerance + relative * smaller) continue;
    // Pairs come sorted by bodies: parts of one body pair are adjacent.
    if (!overlaps.empty() && overlaps.back().body_a == pair.body_a && overlaps.back().body_b == pair.body_b) {
      if (depth > overlaps.back().depth) overlaps.back() = Overlap{pair.body_a, pair.body_b, pair.part_a, pair.part_b, depth};
    } else {
      overlaps.push_back(Overlap{pair.body_a, pair.body_b, pair.part_a, pair.part_b, depth});
    }
  }
  return overlaps;
}

}  // namespace oba::collision
