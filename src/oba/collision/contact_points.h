// Contact points of a touching pair (section 3.2).
//
// "A feature (vertex, edge, or face) of A and a feature of B touch the
// separating plane, and these features intersect at a point, line segment,
// or convex polygon. That point, the endpoints of the line segment, or the
// vertices of that polygon are the contact points."
//
// Here the feature of A is the set of its vertices within `tolerance` of its
// support value max_A n·q (of B: within tolerance of min_B n·q). Both are
// projected onto the plane in its 2-D frame (n_x, n_y), reduced to their
// convex hulls (a point, a segment or a polygon) and intersected: polygon ∩
// polygon by Sutherland-Hodgman clipping, segment ∩ polygon by clipping the
// segment's parameter, segment ∩ segment by their crossing point or, when
// parallel, their common part. A pair whose gap min_B n·q − max_A n·q exceeds
// the tolerance has no contact. When rounding leaves the intersection empty
// (features meeting at a corner), the midpoint of the pair's witness points
// is the single contact. Two stacked cubes give 8 points when the upper one is
// turned about the vertical, 4 when aligned; an edge on a face 2; a vertex on
// a face 1; a sphere, whose feature is one point, always 1.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "oba/collision/placed_part.h"
#include "oba/collision/separating_plane.h"

namespace oba::collision {

struct Contact {
  Vec3 point = Vec3::Zero();  // world, on the separating plane
  // The collision frame of sections 3.1.3 and 3.2.1: n from A to B and
  // ny = n × nx, right-handed and orthonormal.
  Vec3 n = Vec3::UnitZ();
  Vec3 nx = Vec3::UnitX();
  Vec3 ny = Vec3::UnitY();
  double separation = 0.0;  // the pair's min_B n·q − max_A n·q (≤ tolerance)
  int body_a = -1, part_a = -1;
  int body_b = -1, part_b = -1;
};

// A deterministic tangent basis of unit n: nx is the world axis least
// aligned with n made orthogonal to it, ny = n × nx.
void tangent_frame(const Vec3& n, Vec3& nx, Vec3& ny);

// Reused buffers of contact generation.
struct ContactScratch {
  std::vector<Eigen::Vector2d> points, hull_a, hull_b, clip_in, clip_out;
};

// Appends the contact points of the pair to `out` (none if its gap exceeds
// `tolerance`) and returns how many it appended.
int find_contact_points(const PlacedPart& a, const PlacedPart& b, const SeparatingPlane& plane, double tolerance,
                        ContactScratch& scratch, std::vector<Contact>& out);

}  // namespace oba::collision
