// Distance between two convex parts by GJK (Gilbert, Johnson, Keerthi 1988)
// on the Minkowski difference M = B − A, warm-started from the last simplex.
//
// Why GJK and not Lin-Canny's feature walk (the paper's choice, section
// 3.1.1): both are exact on polytopes, both exploit coherence; GJK needs only
// a support function, so it treats polyhedra and sphere centres alike, and it
// has no cycling cases to special-case. Coherence comes from the cache: the
// vertex pairs (i_A, i_B) of the final simplex are kept, re-evaluated at the
// new poses and the iteration continues from them, so a query after a small
// motion usually ends after one support evaluation (one "witness" check, as in
// Lin-Canny).
//
// Exactness: the sub-distance step finds the closest point of the simplex's
// hull by solving the small Gram systems and falling back to the boundary
// when the unconstrained minimiser lies outside (a convex quadratic attains
// its constrained minimum on the boundary then). The loop stops when the
// support point adds nothing (the same vertex pair, or v·w within 1e-14·|v|²
// of |v|²), i.e. at the exact closest feature pair of two polytopes. The
// caller then measures the gap min_B n·q − max_A n·q along n = v/|v|, which is
// stationary in n at the optimum, so its error is second order in the error of
// n: far below the 1e-9 relative the tests ask for.
#pragma once

#include <array>
#include <span>

#include "oba/collision/placed_part.h"
#include "oba/geometry/types.h"

namespace oba::collision {

// The simplex of the last query: vertex indices of A and B (-1: a sphere's
// centre) for each of its points.
struct GjkCache {
  std::array<int, 4> vertex_a{};
  std::array<int, 4> vertex_b{};
  int size = 0;  // 0: cold
  // The pair's size (sum of bounding radii), computed on the first query.
  double scale = 0.0;
};

struct GjkResult {
  // kSeparated: v is the closest point of M to the origin, |v| the distance
  // between the polyhedra (sphere parts contribute their centres only).
  // kIntersecting: the origin is in M, or within 1e-12 of the parts' size of
  // it (touching): the caller resolves these by separating axes.
  enum class Status { kSeparated, kIntersecting };
  Status status = Status::kIntersecting;
  Vec3 v = Vec3::Zero();        // b − a
  Vec3 point_a = Vec3::Zero();  // closest point of A (world)
  Vec3 point_b = Vec3::Zero();  // closest point of B (world)
  int iterations = 0;           // support evaluations
};

// Distance between the polyhedral (or centre-point, for a sphere) cores of
// `a` and `b`. Reads and updates `cache` (pass a fresh one for a cold query).
GjkResult gjk_distance(const PlacedPart& a, const PlacedPart& b, GjkCache& cache);

// The same restricted to vertex subsets (indices; -1 a sphere's centre),
// always from the same start: the canonical answer for given closest
// features, whatever simplex led to them (see separating_plane.cpp).
GjkResult gjk_between_features(const PlacedPart& a, std::span<const int> feature_a, const PlacedPart& b,
                               std::span<const int> feature_b, double scale);

}  // namespace oba::collision
