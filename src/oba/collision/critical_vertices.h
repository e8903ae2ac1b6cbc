// Critical vertices of a close pair (section 3.1.5 and its footnote 2).
//
// Only the vertices near the separating plane get a constraint (11) or (12)
// in the position-update QP: those inside the slab |n·q − d| ≤ slab_width,
// plus every vertex already on the wrong side of the plane (n·q > d for A,
// n·q < d for B), however deep. Together: n·q ≥ d − w for A and n·q ≤ d + w
// for B. The position update keeps the union over its iterations; this
// function reports the vertices critical now.
//
// A sphere has no vertices; its support point along the plane normal plays
// the vertex's role and is reported as kSphereSupport. Its body-frame point
// c + r Rᵀn moves with n, so the position update must not linearise it as a
// fixed vertex. Instead, with c the world centre: for every n, max over the
// sphere of n·q = n·c + r exactly (|n| = 1), so equation (11) holds for the
// sphere of A when it holds for the point q_a = c with its right-hand side
// lowered by r:
//   n·Δx_a − (n × (c − x_a))·Δr_a + (n_x·c) δx + (n_y·c) δy − d ≤ −n·c − r,
// and (12) for a sphere of B with q_b = c and right-hand side −n·c + r. To
// first order |n + δx n_x + δy n_y| = 1, so this is exact to the same order
// as (11) itself. Equivalently, (11) and (12) may be written for the point
// q = c + r n (A) or c − r n (B) recomputed from the current n at every
// iteration: since n × n = 0 and n_x·n = n_y·n = 0, every coefficient is the
// same as for c and only the right-hand side moves by r.
#pragma once

#include <vector>

#include "oba/collision/placed_part.h"
#include "oba/collision/separating_plane.h"

namespace oba::collision {

// The vertex id of a sphere's support point.
inline constexpr int kSphereSupport = -1;

struct CriticalVertices {
  std::vector<int> a;  // vertex indices of part A (or kSphereSupport)
  std::vector<int> b;  // vertex indices of part B
};

// Fills `out` (cleared first; its capacity is reused) with the critical
// vertices of the pair for `plane` and the slab half-width `slab_width`.
void find_critical_vertices(const PlacedPart& a, const PlacedPart& b, const SeparatingPlane& plane,
                            double slab_width, CriticalVertices& out);

}  // namespace oba::collision
