// Broad phase (section 3.1.1: "bounding boxes for pre-sorting"): the pairs
// of convex parts whose world bounding boxes, grown by a margin, overlap.
//
// Sweep and prune along the axis in which the box centres spread most: the
// boxes are sorted by their lower bound on that axis and each is compared
// with the boxes that start before it ends, then on the other two axes. The
// order is kept between calls and re-sorted by insertion, which is linear
// for the small motions of successive iterations and frames (a full sort
// when the axis changes or insertion would be quadratic). Cost O(n + k) for
// k overlapping pairs after the first call; O(n log n) for the first.
//
// Pairs that can never be close pairs are skipped: two parts of one body,
// two bodies that cannot move (static and animated), and two bodies linked
// by a joint (section 3.3). The output is sorted, so it does not depend on
// the sweep order.
#pragma once

#include <compare>
#include <cstdint>
#include <span>
#include <vector>

#include "oba/geometry/convex_part.h"
#include "oba/geometry/pose.h"
#include "oba/world/world.h"

namespace oba::collision {

// Two convex parts of two bodies, body_a < body_b.
struct PartPair {
  int body_a = -1, part_a = -1;
  int body_b = -1, part_b = -1;
  auto operator<=>(const PartPair&) const = default;
};

struct Aabb {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
};

// The world bounding box of a part of a body at `pose` (exact: over the
// vertices, or the sphere's centre ± radius).
Aabb part_aabb(const ConvexPart& part, const Mat3& rotation, const Vec3& position);

class BroadPhase {
 public:
  // The pairs of parts whose boxes, each grown by margin/2, overlap: every
  // pair of parts closer than `margin` is among them. `poses` has one pose
  // per body of `world`. The result stays valid until the next call.
  const std::vector<PartPair>& find_pairs(const World& world, std::span<const Pose> poses, double margin);

 private:
  struct Proxy {
    Aabb box;
    int body = 0, part = 0;
  };
  void sort_along(int axis);

  std::vector<Proxy> proxies_;   // in body, part order
  std::vector<int> order_;       // proxies sorted by box.lo[axis_]
  std::vector<Proxy> sorted_;    // proxies_ in that order, contiguous for the sweep
  std::vector<char> dynamic_;    // per body
  std::vector<std::uint64_t> linked_;  // sorted (min, max) body pairs with a joint
  std::vector<PartPair> pairs_;
  int axis_ = -1;
};

}  // namespace oba::collision
