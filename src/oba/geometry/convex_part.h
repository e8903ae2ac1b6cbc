// One convex piece of a body: a polyhedron or a sphere, in body coordinates.
//
// Every body is a rigid union of convex parts (section 3.4): a convex body has
// one part, a non-convex one several. All collision constraints are built per
// part; the motion belongs to the body. Part geometry is stored already in the
// body frame (origin at the body's centre of mass) so that a world point is
// simply R q_body + x.
#pragma once

#include "oba/geometry/convex_polyhedron.h"
#include "oba/geometry/types.h"

namespace oba {

struct ConvexPart {
  enum class Kind { kPolyhedron, kSphere };

  Kind kind = Kind::kPolyhedron;
  ConvexPolyhedron polyhedron;  // kPolyhedron: vertices in body coordinates
  Vec3 center = Vec3::Zero();   // kSphere: centre in body coordinates
  double radius = 0.0;          // kSphere

  static ConvexPart make_polyhedron(ConvexPolyhedron p) {
    ConvexPart part;
    part.polyhedron = std::move(p);
    return part;
  }
  static ConvexPart make_sphere(const Vec3& c, double r) {
    ConvexPart part;
    part.kind = Kind::kSphere;
    part.center = c;
    part.radius = r;
    return part;
  }

  bool is_sphere() const { return kind == Kind::kSphere; }

  // The farthest point of the part along `direction` (body coordinates).
  Vec3 support(const Vec3& direction) const {
    if (is_sphere()) return center + radius * direction.normalized();
    return polyhedron.vertices()[polyhedron.support_vertex(direction)];
  }
};

}  // namespace oba
