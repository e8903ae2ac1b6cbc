// Broad phase (section 3.1.1: "bounding boxes for pre-sorting"): the pairs
// of convex parts whose world bounding boxes, grown by a margin, overlap.
//
// A bounding-volume tree over the parts' boxes (median splits along the
// widest spread of box centres, up to 4 parts per leaf), queried once per
// part: O(n log n + k) for k pairs. Between calls (the iterations of a
// position update, then the frames) the tree keeps its topology and is only
// refitted, bottom-up in O(n); it is rebuilt when its total surface area has
// grown by a third over the freshly built one, or when the number of parts
// changes. The tree's shape never affects the result, only the time.
//
// Sweep and prune along one axis was tried first and rejected: on a 3-D pile
// each box's interval overlaps a whole slice of the pile, n^(2/3) boxes, so
// 10,000 boxes took 43 ms against about 13 for the tree (docs/benchmarks.md).
//
// Pairs that can never be close pairs are skipped: two parts of one body,
// two bodies that cannot move (static and animated), and two bodies linked
// by a joint (section 3.3). The output is sorted, so it does not depend on
// the tree.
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

  bool overlaps(const Aabb& o) const {
    return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y() &&
           lo.z() <= o.hi.z() && o.lo.z() <= hi.z();
  }
  double area() const {
    const Vec3 e = hi - lo;
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  }
};

// The world bounding box of a part of a body at (rotation, position): exact,
// over the vertices, or the sphere's centre ± radius.
Aabb part_aabb(const ConvexPart& part, const Mat3& rotation, const Vec3& position);

class BroadPhase {
 public:
  // The pairs of parts whose boxes, each grown by margin/2, overlap: every
  // pair of parts closer than `margin` is among them. `poses` has one pose
  // per body of `world`. The result stays valid until the next call.
  // With `bodies` (increasing indices), only those bodies' parts take part
  // and only their poses are read: an island's bodies and the bodies that
  // cannot move (sim/islands.h).
  const std::vector<PartPair>& find_pairs(const World& world, std::span<const Pose> poses, double margin,
                                          std::span<const int> bodies = {});

  // Tree rebuilds so far (refits are the rest of the calls).
  int rebuilds() const { return rebuilds_; }

 private:
  struct Proxy {
    Aabb box;
    int body = 0, part = 0;
  };
  struct Node {
    Aabb box;
    int left = -1, right = -1;  // children; -1 for a leaf
    int first = 0, count = 0;   // a leaf's range in items_
  };
  int build(int begin, int end);
  double refit();

  std::vector<Proxy> proxies_;  // in body, part order
  std::vector<int> items_;      // proxy indices in leaf order
  std::vector<Node> nodes_;     // pre-order: children after their parent
  double built_area_ = 0.0;
  int rebuilds_ = 0;
  std::vector<char> dynamic_;          // per body
  std::vector<std::uint64_t> linked_;  // sorted (min, max) body pairs with a joint
  std::vector<PartPair> pairs_;
};

}  // namespace oba::collision
