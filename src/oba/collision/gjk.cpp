#include "oba/collision/gjk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace oba::collision {
namespace {

struct SimplexPoint {
  Vec3 w = Vec3::Zero();  // b − a
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  int ia = -1, ib = -1;
};

struct Simplex {
  std::array<SimplexPoint, 4> p;
  int size = 0;
};

Vec3 point_of(const PlacedPart& part, int index) {
  return index < 0 ? part.world_center() : part.world_vertex(index);
}

// Support of a whole part (a sphere part contributes its centre, index -1).
struct PartSupport {
  const PlacedPart& part;
  Vec3 operator()(const Vec3& direction, int& index) const {
    if (part.is_sphere()) {
      index = -1;
      return part.world_center();
    }
    part.max_projection(direction, &index);
    return part.world_vertex(index);
  }
};

// Support over a subset of a part's vertices (first maximum in list order).
struct SubsetSupport {
  const PlacedPart& part;
  std::span<const int> ids;
  Vec3 operator()(const Vec3& direction, int& index) const {
    index = ids[0];
    Vec3 best = point_of(part, ids[0]);
    double best_dot = direction.dot(best);
    for (size_t k = 1; k < ids.size(); ++k) {
      const Vec3 q = point_of(part, ids[k]);
      const double p = direction.dot(q);
      if (p > best_dot) {
        best_dot = p;
        best = q;
        index = ids[k];
      }
    }
    return best;
  }
};

// Closest point to the origin of the hull of a sub-simplex, as weights over
// the simplex points: the result keeps only the points with positive weight.
struct Closest {
  Vec3 v;
  std::array<double, 4> weight{};
  std::array<int, 4> index{};  // which simplex points carry the weights
  int size = 0;
  bool contains_origin = false;
};

Closest closest_point(const Vec3& p0, int i0) {
  Closest c;
  c.v = p0;
  c.weight[0] = 1.0;
  c.index[0] = i0;
  c.size = 1;
  return c;
}

Closest closest_segment(const Vec3& p0, const Vec3& p1, int i0, int i1) {
  const Vec3 e = p1 - p0;
  const double ee = e.squaredNorm();
  const double t = ee > 0.0 ? -p0.dot(e) / ee : 0.0;
  if (t <= 0.0) return closest_point(p0, i0);
  if (t >= 1.0) return closest_point(p1, i1);
  Closest c;
  c.v = p0 + t * e;
  // One more projection makes v perpendicular to the edge to rounding of v
  // itself, not of p0: near contact |v| ≪ |p0|, and a tilt of n along an
  // edge would change the gap min_B n·q − max_A n·q to first order.
  c.v -= (c.v.dot(e) / ee) * e;
  c.weight = {1.0 - t, t, 0.0, 0.0};
  c.index = {i0, i1, 0, 0};
  c.size = 2;
  return c;
}

// The better (closer to the origin) of two candidates; the first on a tie, so
// that the choice is deterministic.
const Closest& better(const Closest& x, const Closest& y) {
  return y.v.squaredNorm() < x.v.squaredNorm() ? y : x;
}

Closest closest_triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, int i0, int i1, int i2) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const double a = e1.squaredNorm(), b = e1.dot(e2), c = e2.squaredNorm();
  const double det = a * c - b * b;  // |e1 × e2|²
  if (det > 1e-24 * a * c) {
    // Minimiser of |p0 + s e1 + t e2|² over the plane (the 2×2 Gram system).
    const double r1 = -e1.dot(p0), r2 = -e2.dot(p0);
    const double s = (c * r1 - b * r2) / det, t = (a * r2 - b * r1) / det;
    if (s >= 0.0 && t >= 0.0 && s + t <= 1.0) {
      Closest cl;
      // The projection along the face normal: exactly perpendicular to the
      // face, which is what the separating direction must be.
      const Vec3 n = e1.cross(e2);
      cl.v = n * (n.dot(p0) / n.squaredNorm());
      cl.weight = {1.0 - s - t, s, t, 0.0};
      cl.index = {i0, i1, i2, 0};
      cl.size = 3;
      return cl;
    }
  }
  // Outside (or degenerate): the constrained minimum is on the boundary.
  const Closest c01 = closest_segment(p0, p1, i0, i1);
  const Closest c02 = closest_segment(p0, p2, i0, i2);
  const Closest c12 = closest_segment(p1, p2, i1, i2);
  return better(better(c01, c02), c12);
}

Closest closest_tetrahedron(const Simplex& s) {
  const Vec3& p0 = s.p[0].w;
  const Vec3 e1 = s.p[1].w - p0, e2 = s.p[2].w - p0, e3 = s.p[3].w - p0;
  const double det = e1.dot(e2.cross(e3));
  const double scale = e1.norm() * e2.norm() * e3.norm();
  if (std::abs(det) > 1e-12 * scale) {
    // Barycentric coordinates of the origin by Cramer's rule.
    const Vec3 r = -p0;
    const double x = r.dot(e2.cross(e3)) / det;
    const double y = e1.dot(r.cross(e3)) / det;
    const double z = e1.dot(e2.cross(r)) / det;
    if (x >= 0.0 && y >= 0.0 && z >= 0.0 && x + y + z <= 1.0) {
      Closest c;
      c.v = Vec3::Zero();
      c.contains_origin = true;
      c.size = 4;
      c.weight = {1.0 - x - y - z, x, y, z};
      c.index = {0, 1, 2, 3};
      return c;
    }
  }
  const Closest f0 = closest_triangle(s.p[1].w, s.p[2].w, s.p[3].w, 1, 2, 3);
  const Closest f1 = closest_triangle(s.p[0].w, s.p[2].w, s.p[3].w, 0, 2, 3);
  const Closest f2 = closest_triangle(s.p[0].w, s.p[1].w, s.p[3].w, 0, 1, 3);
  const Closest f3 = closest_triangle(s.p[0].w, s.p[1].w, s.p[2].w, 0, 1, 2);
  return better(better(better(f0, f1), f2), f3);
}

Closest closest_of(const Simplex& s) {
  switch (s.size) {
    case 1: return closest_point(s.p[0].w, 0);
    case 2: return closest_segment(s.p[0].w, s.p[1].w, 0, 1);
    case 3: return closest_triangle(s.p[0].w, s.p[1].w, s.p[2].w, 0, 1, 2);
    default: return closest_tetrahedron(s);
  }
}

// Keeps only the points that carry weight, in their order.
Simplex reduce(const Simplex& s, const Closest& c) {
  Simplex r;
  r.size = c.size;
  for (int i = 0; i < c.size; ++i) r.p[static_cast<size_t>(i)] = s.p[static_cast<size_t>(c.index[static_cast<size_t>(i)])];
  return r;
}

bool contains(const Simplex& s, int ia, int ib) {
  for (int i = 0; i < s.size; ++i) {
    if (s.p[static_cast<size_t>(i)].ia == ia && s.p[static_cast<size_t>(i)].ib == ib) return true;
  }
  return false;
}

SimplexPoint make_point(const PlacedPart& a, const PlacedPart& b, int ia, int ib) {
  SimplexPoint p;
  p.ia = ia;
  p.ib = ib;
  p.a = point_of(a, ia);
  p.b = point_of(b, ib);
  p.w = p.b - p.a;
  return p;
}

// The GJK iteration from simplex `s` with supports sa (of A) and sb (of B).
template <class SupportA, class SupportB>
GjkResult iterate(const SupportA& sa, const SupportB& sb, Simplex s, double scale, GjkCache& cache, int iterations) {
  constexpr int kMaxIterations = 64;
  constexpr double kRelativeGap = 1e-14;
  const double touching2 = (1e-12 * scale) * (1e-12 * scale);
  GjkResult result;
  result.iterations = iterations;
  Closest c = closest_of(s);
  s = reduce(s, c);
  bool intersecting = c.contains_origin;

  for (int it = 0; it < kMaxIterations && !intersecting; ++it) {
    const Vec3 v = c.v;
    const double vv = v.squaredNorm();
    if (vv <= touching2) {
      intersecting = true;
      break;
    }
    int ia = 0, ib = 0;
    const Vec3 pa = sa(v, ia);
    const Vec3 pb = sb(-v, ib);
    ++result.iterations;
    const Vec3 w = pb - pa;
    // v·w is |v| times a lower bound on the distance: stop when it meets |v|².
    if (contains(s, ia, ib) || vv - v.dot(w) <= kRelativeGap * vv) break;
    Simplex grown = s;
    SimplexPoint& np = grown.p[static_cast<size_t>(grown.size++)];
    np.ia = ia;
    np.ib = ib;
    np.a = pa;
    np.b = pb;
    np.w = w;
    const Closest nc = closest_of(grown);
    if (nc.contains_origin) {
      intersecting = true;
      s = grown;
      break;
    }
    // Rounding can stall progress at the optimum; keep the better simplex.
    if (nc.v.squaredNorm() >= vv) break;
    c = nc;
    s = reduce(grown, nc);
  }

  cache.size = s.size;
  for (int i = 0; i < s.size; ++i) {
    cache.vertex_a[static_cast<size_t>(i)] = s.p[static_cast<size_t>(i)].ia;
    cache.vertex_b[static_cast<size_t>(i)] = s.p[static_cast<size_t>(i)].ib;
  }
  if (intersecting || c.v.squaredNorm() <= touching2) {
    result.status = GjkResult::Status::kIntersecting;
    return result;
  }
  result.status = GjkResult::Status::kSeparated;
  result.v = c.v;
  for (int i = 0; i < c.size; ++i) {
    const SimplexPoint& p = s.p[static_cast<size_t>(i)];
    result.point_a += c.weight[static_cast<size_t>(i)] * p.a;
    result.point_b += c.weight[static_cast<size_t>(i)] * p.b;
  }
  return result;
}

}  // namespace

GjkResult gjk_distance(const PlacedPart& a, const PlacedPart& b, GjkCache& cache) {
  if (cache.scale <= 0.0) cache.scale = a.bounding_radius() + b.bounding_radius();
  Simplex s;
  int iterations = 0;
  if (cache.size > 0) {
    // Warm start: the last simplex at the new poses.
    for (int i = 0; i < cache.size; ++i) {
      s.p[static_cast<size_t>(i)] =
          make_point(a, b, cache.vertex_a[static_cast<size_t>(i)], cache.vertex_b[static_cast<size_t>(i)]);
    }
    s.size = cache.size;
  } else {
    const Vec3 d = b.world_centroid() - a.world_centroid();
    int ia = 0, ib = 0;
    PartSupport{a}(d, ia);
    PartSupport{b}(-d, ib);
    s.p[0] = make_point(a, b, ia, ib);
    s.size = 1;
    iterations = 1;
  }
  return iterate(PartSupport{a}, PartSupport{b}, s, cache.scale, cache, iterations);
}

GjkResult gjk_between_features(const PlacedPart& a, std::span<const int> feature_a, const PlacedPart& b,
                               std::span<const int> feature_b, double scale) {
  Simplex s;
  s.p[0] = make_point(a, b, feature_a[0], feature_b[0]);
  s.size = 1;
  GjkCache unused;
  return iterate(SubsetSupport{a, feature_a}, SubsetSupport{b, feature_b}, s, scale, unused, 1);
}

}  // namespace oba::collision
