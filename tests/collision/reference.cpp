#include "reference.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace oba::reference {

std::vector<Vec3> world_vertices(const ConvexPolyhedron& p, const Pose& pose) {
  std::vector<Vec3> out;
  for (const Vec3& v : p.vertices()) out.push_back(pose.apply(v));
  return out;
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 e = b - a;
  const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (a + t * e - p).norm();
}

double segment_segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Interior stationary point of |p0 + s r − q0 − t w|² if inside [0,1]²,
  // else the best of the four endpoint-to-segment distances.
  const Vec3 r = p1 - p0, w = q1 - q0, o = p0 - q0;
  const double a = r.dot(r), b = r.dot(w), c = w.dot(w), d = r.dot(o), e = w.dot(o);
  const double det = a * c - b * b;
  double best = std::min({point_segment_distance(p0, q0, q1), point_segment_distance(p1, q0, q1),
                          point_segment_distance(q0, p0, p1), point_segment_distance(q1, p0, p1)});
  if (det > 1e-20 * a * c) {
    const double s = (b * e - c * d) / det, t = (a * e - b * d) / det;
    if (s > 0 && s < 1 && t > 0 && t < 1) best = std::min(best, (p0 + s * r - q0 - t * w).norm());
  }
  return best;
}

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const double h = n.dot(p - a);
  const Vec3 q = p - h * n;  // projection onto the plane
  const bool inside = n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 &&
                      n.dot((a - c).cross(q - c)) >= 0;
  if (inside) return std::abs(h);
  return std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c), point_segment_distance(p, c, a)});
}

namespace {

double point_to_faces(const Vec3& p, const ConvexPolyhedron& poly, const std::vector<Vec3>& wv) {
  double best = std::numeric_limits<double>::infinity();
  for (const PolyhedronFace& f : poly.faces()) {
    for (size_t i = 1; i + 1 < f.vertices.size(); ++i) {
      best = std::min(best, point_triangle_distance(p, wv[static_cast<size_t>(f.vertices[0])],
                                                    wv[static_cast<size_t>(f.vertices[i])],
                                                    wv[static_cast<size_t>(f.vertices[i + 1])]));
    }
  }
  return best;
}

}  // namespace

double polyhedra_distance(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b, const Pose& pb) {
  const std::vector<Vec3> wa = world_vertices(a, pa), wb = world_vertices(b, pb);
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& p : wa) best = std::min(best, point_to_faces(p, b, wb));
  for (const Vec3& p : wb) best = std::min(best, point_to_faces(p, a, wa));
  for (const PolyhedronEdge& ea : a.edges()) {
    for (const PolyhedronEdge& eb : b.edges()) {
      best = std::min(best, segment_segment_distance(wa[static_cast<size_t>(ea.a)], wa[static_cast<size_t>(ea.b)],
                                                     wb[static_cast<size_t>(eb.a)], wb[static_cast<size_t>(eb.b)]));
    }
  }
  return best;
}

double point_polyhedron_signed_distance(const Vec3& p, const ConvexPolyhedron& poly, const Pose& pose) {
  const std::vector<Vec3> wv = world_vertices(poly, pose);
  double inside_depth = std::numeric_limits<double>::infinity();
  bool inside = true;
  for (const PolyhedronFace& f : poly.faces()) {
    const Vec3 n = pose.rotate(f.normal);
    const double h = n.dot(p - wv[static_cast<size_t>(f.vertices[0])]);
    if (h > 0) inside = false;
    inside_depth = std::min(inside_depth, -h);
  }
  return inside ? -inside_depth : point_to_faces(p, poly, wv);
}

Penetration minkowski_penetration(const ConvexPolyhedron& a, const Pose& pa, const ConvexPolyhedron& b,
                                  const Pose& pb) {
  std::vector<Vec3> diff;
  for (const Vec3& qb : world_vertices(b, pb)) {
    for (const Vec3& qa : world_vertices(a, pa)) diff.push_back(qb - qa);
  }
  const auto hull = ConvexPolyhedron::from_points(diff, 1e-12);
  Penetration p;
  p.depth = std::numeric_limits<double>::infinity();
  if (!hull.ok()) return p;
  for (const PolyhedronFace& f : hull.value().faces()) {
    if (f.offset < p.depth) {
      p.depth = f.offset;
      p.n = -f.normal;
    }
  }
  return p;
}

double separation_along(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const Vec3& u) {
  double max_a = -std::numeric_limits<double>::infinity(), min_b = std::numeric_limits<double>::infinity();
  for (const Vec3& q : a) max_a = std::max(max_a, u.dot(q));
  for (const Vec3& q : b) min_b = std::min(min_b, u.dot(q));
  return min_b - max_a;
}

Quat random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Quat q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized();
}

ConvexPolyhedron random_polyhedron(std::mt19937_64& rng, int points, double radius) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.6, 1.0);
  for (;;) {
    std::vector<Vec3> cloud;
    // Anisotropic clouds, so that faces of every size and slant appear.
    const Vec3 stretch(u(rng), u(rng), u(rng));
    for (int i = 0; i < points; ++i) {
      const Vec3 d = Vec3(g(rng), g(rng), g(rng)).normalized();
      cloud.push_back(radius * u(rng) * d.cwiseProduct(stretch));
    }
    auto poly = ConvexPolyhedron::from_points(cloud);
    if (poly.ok()) return std::move(poly).value();
  }
}

ConvexPolyhedron random_box(std::mt19937_64& rng, double max_half) {
  std::uniform_real_distribution<double> u(0.2 * max_half, max_half);
  return ConvexPolyhedron::box(Vec3(u(rng), u(rng), u(rng)));
}

}  // namespace oba::reference
