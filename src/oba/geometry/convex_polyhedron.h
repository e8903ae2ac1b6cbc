// A convex polyhedron with its full boundary: vertices, faces and edges.
//
// Collision geometry (separating planes, critical vertices, contact points of
// sections 3.1 and 3.2) needs all three kinds of feature, so they are built
// once, from a point cloud, by Qhull, and kept. Coordinates are local to the
// shape; the owning convex part places them in its body.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "oba/geometry/pose.h"
#include "oba/geometry/types.h"
#include "oba/util/result.h"

namespace oba {

struct PolyhedronFace {
  std::vector<int> vertices;  // counter-clockwise seen from outside
  Vec3 normal;                // outward unit normal
  double offset = 0.0;        // normal · q = offset for every q on the face
};

struct PolyhedronEdge {
  int a = 0, b = 0;            // vertex indices, a < b
  int left = 0, right = 0;     // the two faces that share the edge
};

class ConvexPolyhedron {
 public:
  // The convex hull of `points`. Fails with a message naming the offending
  // input when there are fewer than four points, two points closer than
  // `duplicate_tolerance` (relative to the cloud's size), or when the points
  // are coplanar or collinear, so that the hull has no volume.
  static Result<ConvexPolyhedron> from_points(std::span<const Vec3> points,
                                              double duplicate_tolerance = 1e-9);

  // An axis-aligned box centred at the origin.
  static ConvexPolyhedron box(const Vec3& half_extents);

  // A right prism: a regular polygon of `sides` sides and circumradius
  // `radius` in the xy plane, extruded from z = -half_height to +half_height.
  static ConvexPolyhedron prism(int sides, double radius, double half_height);

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<PolyhedronFace>& faces() const { return faces_; }
  const std::vector<PolyhedronEdge>& edges() const { return edges_; }

  // The vertex with the largest projection on `direction` (a support point).
  int support_vertex(const Vec3& direction) const;

  // The intersection of this polyhedron with the half-space n·q ≤ offset, or
  // an empty polyhedron (no vertices) when nothing of volume is left.
  ConvexPolyhedron clipped(const Vec3& n, double offset) const;

  // The same polyhedron moved rigidly by `pose` (vertices, normals, offsets).
  ConvexPolyhedron transformed(const Pose& pose) const;

  bool empty() const { return vertices_.empty(); }

 private:
  static Result<ConvexPolyhedron> build_hull(std::span<const Vec3> points);

  std::vector<Vec3> vertices_;
  std::vector<PolyhedronFace> faces_;
  std::vector<PolyhedronEdge> edges_;
};

}  // namespace oba
