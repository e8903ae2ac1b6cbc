#include "oba/collision/separating_plane.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace oba::collision {
namespace {

// The support point of a part along n (max_projection's maximiser), world.
Vec3 support_point(const PlacedPart& p, const Vec3& n, int vertex) {
  if (p.is_sphere()) return p.world_center() + p.part->radius * n;
  return p.world_vertex(vertex);
}

// Equation (13) and the signed distance along a chosen unit normal.
SeparatingPlane plane_along(const PlacedPart& a, const PlacedPart& b, const Vec3& n) {
  SeparatingPlane plane;
  plane.n = n;
  int va = -1, vb = -1;
  plane.max_a = a.max_projection(n, &va);
  plane.min_b = b.min_projection(n, &vb);
  plane.d = 0.5 * (plane.max_a + plane.min_b);
  plane.distance = plane.min_b - plane.max_a;
  plane.point_a = support_point(a, n, va);
  plane.point_b = support_point(b, -n, vb);
  return plane;
}

// A sphere centre c (world) inside polyhedron p: the face nearest to c and
// its depth offset − n·c (section 3.1.6: the sphere leaves most swiftly
// through it).
Vec3 nearest_face_normal(const PlacedPart& p, const Vec3& c) {
  const Vec3 cb = p.rotation.transpose() * (c - p.position);
  const auto& faces = p.polyhedron().faces();
  double best = std::numeric_limits<double>::infinity();
  Vec3 normal = Vec3::UnitZ();
  for (const PolyhedronFace& f : faces) {
    const double depth = f.offset - f.normal.dot(cb);
    if (depth < best) {
      best = depth;
      normal = f.normal;
    }
  }
  return p.rotation * normal;
}

// The vertices of `p` within eps of its support value along n (or its
// centre, for a sphere): the closest feature seen from the other part.
void feature_along(const PlacedPart& p, const Vec3& n, double eps, std::vector<int>& out) {
  out.clear();
  if (p.is_sphere()) {
    out.push_back(-1);
    return;
  }
  const Vec3 nb = p.rotation.transpose() * n;
  const auto& v = p.polyhedron().vertices();
  double h = -std::numeric_limits<double>::infinity();
  for (const Vec3& q : v) h = std::max(h, nb.dot(q));
  for (int i = 0; i < static_cast<int>(v.size()); ++i) {
    if (nb.dot(v[static_cast<size_t>(i)]) >= h - eps) out.push_back(i);
  }
}

}  // namespace

SeparatingPlane separating_plane(const PlacedPart& a, const PlacedPart& b, PairCache& cache,
                                 NarrowPhaseScratch& scratch) {
  if (a.is_sphere() && b.is_sphere()) {
    const Vec3 v = b.world_center() - a.world_center();
    const double length = v.norm();
    const double scale = a.part->radius + b.part->radius;
    return plane_along(a, b, length > 1e-15 * scale ? Vec3(v / length) : Vec3::UnitZ());
  }
  GjkResult g = gjk_distance(a, b, cache.gjk);
  if (g.status == GjkResult::Status::kSeparated) {
    // Canonical answer: GJK again, over the closest features only (the
    // vertices within 1e-9 of the size of the support planes) and from a
    // fixed start. The features contain the true closest points, so the
    // distance is unchanged, and since they do not depend on the path GJK
    // took, a warm query returns bit for bit what a cold one does.
    //
    // n0 is only as exact as GJK's v: a tilt of 1e-9 across a 5 m floor
    // moves its far vertices by more than the 1e-9 band, and the feature
    // then misses part of the closest face (one corner of the floor instead
    // of its top): the distance between such features is longer than GJK's,
    // which bounds the true distance from above. Then the band widens a
    // thousandfold, at most three times, and GJK's own answer stands if no
    // band gives features as close as that.
    const Vec3 n0 = g.v.normalized();
    const double gjk_distance2 = g.v.squaredNorm();
    for (double eps = 1e-9 * cache.gjk.scale; eps <= 1e-3 * cache.gjk.scale; eps *= 1e3) {
      feature_along(a, n0, eps, scratch.feature_a);
      feature_along(b, -n0, eps, scratch.feature_b);
      const GjkResult canonical = gjk_between_features(a, scratch.feature_a, b, scratch.feature_b, cache.gjk.scale);
      if (canonical.status == GjkResult::Status::kSeparated &&
          canonical.v.squaredNorm() <= gjk_distance2 * (1.0 + 1e-12)) {
        g = canonical;
        break;
      }
    }
    SeparatingPlane plane = plane_along(a, b, g.v.normalized());
    // A non-positive gap between polyhedra happens only at the touching
    // limit; the separating axes decide it below.
    const bool polyhedra = !a.is_sphere() && !b.is_sphere();
    if (!polyhedra || plane.distance > 0.0) {
      plane.point_a = a.is_sphere() ? Vec3(g.point_a + a.part->radius * plane.n) : g.point_a;
      plane.point_b = b.is_sphere() ? Vec3(g.point_b - b.part->radius * plane.n) : g.point_b;
      return plane;
    }
  }
  // The polyhedral cores intersect or touch.
  if (b.is_sphere()) return plane_along(a, b, nearest_face_normal(a, b.world_center()));
  if (a.is_sphere()) return plane_along(a, b, -nearest_face_normal(b, a.world_center()));
  const SatResult s = max_separation_axis(a, b, cache.sat, scratch.sat);
  return plane_along(a, b, s.n);
}

}  // namespace oba::collision
