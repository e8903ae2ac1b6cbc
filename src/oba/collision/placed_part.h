// A convex part at a world pose: the input of every narrow-phase query.
//
// Part geometry lives in body coordinates (convex_part.h); a body pose puts it
// in the world as q = R q_body + x (section 2.1). Queries never transform a
// whole polyhedron: a direction is rotated into the body frame instead,
// n·(R v + x) = (Rᵀn)·v + n·x, so a projection costs one dot product per
// vertex and nothing is allocated.
#pragma once

#include <algorithm>
#include <cmath>

#include "oba/geometry/convex_part.h"
#include "oba/geometry/pose.h"
#include "oba/geometry/types.h"

namespace oba::collision {

struct PlacedPart {
  const ConvexPart* part = nullptr;
  Mat3 rotation = Mat3::Identity();  // R of the body
  Vec3 position = Vec3::Zero();      // x of the body
  int body = -1;                     // index in World::bodies (for reports)
  int part_index = -1;               // index in Shape::parts

  PlacedPart() = default;
  PlacedPart(const ConvexPart& p, const Pose& pose, int body_index = -1, int part_idx = -1)
      : part(&p), rotation(pose.rotation()), position(pose.position), body(body_index), part_index(part_idx) {}

  bool is_sphere() const { return part->is_sphere(); }
  const ConvexPolyhedron& polyhedron() const { return part->polyhedron; }
  int vertex_count() const { return is_sphere() ? 0 : static_cast<int>(part->polyhedron.vertices().size()); }

  Vec3 to_world(const Vec3& body_point) const { return rotation * body_point + position; }
  Vec3 world_vertex(int i) const { return to_world(part->polyhedron.vertices()[static_cast<size_t>(i)]); }
  // The sphere's centre in world coordinates.
  Vec3 world_center() const { return to_world(part->center); }

  // max over the part of n·q (the support value h(n)); `vertex` receives the
  // maximising vertex, or -1 for a sphere.
  double max_projection(const Vec3& n, int* vertex = nullptr) const {
    if (is_sphere()) {
      if (vertex != nullptr) *vertex = -1;
      return n.dot(world_center()) + part->radius * n.norm();
    }
    const Vec3 nb = rotation.transpose() * n;
    const auto& v = part->polyhedron.vertices();
    int best = 0;
    double best_dot = nb.dot(v[0]);
    for (int i = 1; i < static_cast<int>(v.size()); ++i) {
      const double p = nb.dot(v[static_cast<size_t>(i)]);
      if (p > best_dot) {
        best_dot = p;
        best = i;
      }
    }
    if (vertex != nullptr) *vertex = best;
    return best_dot + n.dot(position);
  }
  // min over the part of n·q.
  double min_projection(const Vec3& n, int* vertex = nullptr) const { return -max_projection(-n, vertex); }

  // The centre of the part's vertices (or the sphere's centre), world.
  Vec3 world_centroid() const {
    if (is_sphere()) return world_center();
    Vec3 c = Vec3::Zero();
    for (const Vec3& v : part->polyhedron.vertices()) c += v;
    return to_world(c / static_cast<double>(part->polyhedron.vertices().size()));
  }
  // Radius of a ball about world_centroid() holding the part (an upper bound).
  double bounding_radius() const {
    if (is_sphere()) return part->radius;
    Vec3 c = Vec3::Zero();
    for (const Vec3& v : part->polyhedron.vertices()) c += v;
    c /= static_cast<double>(part->polyhedron.vertices().size());
    double r2 = 0.0;
    for (const Vec3& v : part->polyhedron.vertices()) r2 = std::max(r2, (v - c).squaredNorm());
    return std::sqrt(r2);
  }
};

}  // namespace oba::collision
