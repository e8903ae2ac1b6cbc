// The separating plane ⟨n, d⟩ of a pair of convex parts (sections 3.1.1,
// 3.1.3, 3.1.6), in all three cases:
//   separated    n along a shortest segment from A to B (GJK),
//   touching     n along the axis of largest separation (≈ 0),
//   overlapping  n the minimum translation direction of B (separating axes
//                for polyhedra; the nearest face for a sphere centre inside a
//                polyhedron; the line of centres for two spheres),
// and always d by equation (13): d = ½(max_A n·q + min_B n·q).
//
// distance = min_B n·q − max_A n·q is the Euclidean distance when separated
// and minus the penetration depth when overlapping. It is measured along n
// from the parts themselves, so the plane separates every vertex of a
// separated pair by construction: n·q_a ≤ d ≤ n·q_b.
#pragma once

#include <vector>

#include "oba/collision/gjk.h"
#include "oba/collision/placed_part.h"
#include "oba/collision/separating_axes.h"
#include "oba/geometry/types.h"

namespace oba::collision {

struct SeparatingPlane {
  Vec3 n = Vec3::UnitZ();  // unit, from A to B
  double d = 0.0;          // equation (13)
  double distance = 0.0;   // > 0 separated, < 0 overlapping (minus the depth)
  double max_a = 0.0;      // max over A of n·q
  double min_b = 0.0;      // min over B of n·q
  // Closest points when separated; the support points along n otherwise.
  Vec3 point_a = Vec3::Zero();
  Vec3 point_b = Vec3::Zero();

  bool overlapping() const { return distance < 0.0; }
  // Section 3.1.1: a close pair is one closer than the threshold, or overlapping.
  bool close(double close_distance) const { return distance < close_distance; }
};

// Everything a pair remembers between queries (iterations and frames).
struct PairCache {
  GjkCache gjk;
  SatCache sat;
};

// Reused buffers of the narrow phase; one per thread.
struct NarrowPhaseScratch {
  SatScratch sat;
  std::vector<int> feature_a, feature_b;
};

// The separating plane of `a` and `b`. `cache` must belong to this pair (a
// default one for a cold query); warm and cold queries agree.
SeparatingPlane separating_plane(const PlacedPart& a, const PlacedPart& b, PairCache& cache,
                                 NarrowPhaseScratch& scratch);

}  // namespace oba::collision
