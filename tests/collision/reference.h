// Independent brute-force references for the collision tests: nothing here
// shares code with src/oba/collision.
#pragma once

#include <random>
#include <vector>

#include "oba/geometry/convex_part.h"
#include "oba/geometry/pose.h"
#include "oba/geometry/types.h"

namespace oba::reference {

std::vector<Vec3> world_vertices(const ConvexPolyhedron& p, const Pose& pose);

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b);
double segment_segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Distance between two disjoint polyhedra: the minimum over vertex-face and
// edge-edge feature pairs.
double polyhedra_distance(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b, const Pose& pb);

// Whether a point is inside a polyhedron, and its distance to the surface.
double point_polyhedron_signed_distance(const Vec3& p, const ConvexPolyhedron& poly, const Pose& pose);

// Penetration of overlapping polyhedra from the explicit Minkowski difference
// M = B − A (its hull by Qhull): depth = the smallest face offset of M
// (negative when the origin is outside M).
struct Penetration {
  double depth = 0.0;
  Vec3 n = Vec3::Zero();  // B translates along n
};
Penetration minkowski_penetration(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b,
                                  const Pose& pb);

// s(u) = min_B u·q − max_A u·q over world vertex lists.
double separation_along(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const Vec3& u);

// Random inputs.
Quat random_rotation(std::mt19937_64& rng);
ConvexPolyhedron random_polyhedron(std::mt19937_64& rng, int points, double radius);
ConvexPolyhedron random_box(std::mt19937_64& rng, double max_half);

}  // namespace oba::reference
