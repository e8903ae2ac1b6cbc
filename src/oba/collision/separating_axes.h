// Exact penetration of two convex polyhedra by separating axes.
//
// For overlapping (or touching) polyhedra the paper's "separating plane"
// normal n is the direction in which B translates to remove the overlap most
// swiftly (section 3.1.6). With s(n) = min_B n·q − max_A n·q, −s(n) is the
// support function of M = B − A in −n, so the minimum translation is the
// smallest support value of M over its face normals: the faces of A, the
// reversed faces of B, and the Minkowski faces eA × eB of edge pairs whose
// arcs cross on the Gauss map. The maximum of s over these axes is minus
// the penetration depth, exactly (no EPA tolerance, no iteration). For the
// small polyhedra of a scene this is cheap; larger ones are pruned by the
// Gauss-map test, by proximity (an edge farther than the depth from the other
// part cannot span the winning face) and by a bound: a projection loop stops
// as soon as its partial value falls below the best axis so far, and the
// cache supplies last query's winning axis as the first bound. The winner is chosen in a
// fixed order with strict comparisons, so warm and cold give the same axis.
//
// s computed along any unit direction is a valid lower bound, so rounding in
// the Gauss-map test can only cost a degenerate Minkowski face, never report
// a deeper overlap than exists.
#pragma once

#include <vector>

#include "oba/collision/placed_part.h"
#include "oba/geometry/types.h"

namespace oba::collision {

struct SatCache {
  int kind = -1;  // -1 none, 0 face of A, 1 face of B, 2 edge pair
  int i = 0, j = 0;
};

// Reused buffers: world vertices, face normals and offsets, edge arcs.
struct SatScratch {
  std::vector<Vec3> vertices_a, vertices_b;
  std::vector<Vec3> normals_a, normals_b;
  std::vector<double> offsets_a, offsets_b;
  std::vector<Vec3> arcs_a, arcs_b;  // per edge: cross product of its two face normals
  std::vector<int> near_a, near_b;   // edges that can span the winning face
};

struct SatResult {
  Vec3 n = Vec3::UnitZ();   // unit, from A to B
  double separation = 0.0;  // s(n): ≤ 0 when overlapping, minus the depth
};

// The axis of largest separation of two polyhedral parts.
SatResult max_separation_axis(const PlacedPart& a, const PlacedPart& b, SatCache& cache, SatScratch& scratch);

}  // namespace oba::collision
