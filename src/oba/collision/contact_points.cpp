#include "oba/collision/contact_points.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace oba::collision {
namespace {

using Vec2 = Eigen::Vector2d;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

struct Frame {
  Vec3 origin, nx, ny;
  Vec2 project(const Vec3& q) const { return Vec2(nx.dot(q - origin), ny.dot(q - origin)); }
  Vec3 lift(const Vec2& p) const { return origin + p.x() * nx + p.y() * ny; }
};

// The feature of a part: its points within `tolerance` of its support value
// along `dir` (+n for A, −n for B), projected.
void feature(const PlacedPart& p, const Vec3& dir, double tolerance, const Frame& frame, std::vector<Vec2>& out) {
  out.clear();
  if (p.is_sphere()) {
    out.push_back(frame.project(p.world_center() + p.part->radius * dir));
    return;
  }
  const Vec3 db = p.rotation.transpose() * dir;
  const auto& v = p.polyhedron().vertices();
  double h = -std::numeric_limits<double>::infinity();
  for (const Vec3& q : v) h = std::max(h, db.dot(q));
  for (const Vec3& q : v) {
    if (db.dot(q) >= h - tolerance) out.push_back(frame.project(p.to_world(q)));
  }
}

// Convex hull (counter-clockwise, Andrew's monotone chain) of `points`
// (sorted in place). A point within `eps` of the line through its neighbours
// is dropped and points within `eps` merge, so the hull is 1 point, 2
// (a segment) or k ≥ 3 (a polygon).
void convex_hull(std::vector<Vec2>& points, double eps, std::vector<Vec2>& hull) {
  hull.clear();
  if (points.empty()) return;
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  // o → a → p turns counter-clockwise by more than eps (a's distance from o→p).
  const auto left_turn = [eps](const Vec2& o, const Vec2& a, const Vec2& p) {
    return cross(a - o, p - o) > eps * (p - o).norm();
  };
  for (const Vec2& p : points) {
    while (hull.size() >= 2 && !left_turn(hull[hull.size() - 2], hull.back(), p)) hull.pop_back();
    hull.push_back(p);
  }
  const size_t lower = hull.size() + 1;
  for (size_t k = points.size() - 1; k-- > 0;) {
    while (hull.size() >= lower && !left_turn(hull[hull.size() - 2], hull.back(), points[k])) hull.pop_back();
    hull.push_back(points[k]);
  }
  if (hull.size() > 1) hull.pop_back();  // the first point again
  size_t n = 0;
  for (size_t i = 0; i < hull.size(); ++i) {
    if (n > 0 && (hull[i] - hull[n - 1]).norm() <= eps) continue;
    hull[n++] = hull[i];
  }
  while (n > 1 && (hull[n - 1] - hull[0]).norm() <= eps) --n;
  hull.resize(n);
}

// Signed distance of p to the left of the directed line a→b (positive inside
// a counter-clockwise polygon).
double side(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 e = b - a;
  return cross(e, p - a) / e.norm();
}

// Where the edge cur → next crosses the line of signed distances fc, fn:
// the tolerance only classifies points, the crossing is on the true line.
Vec2 crossing(const Vec2& cur, const Vec2& next, double fc, double fn) {
  return cur + std::clamp(fc / (fc - fn), 0.0, 1.0) * (next - cur);
}

// Clips the segment s0 s1 by the counter-clockwise polygon; appends the
// surviving endpoints. Points within eps outside an edge count as inside.
void clip_segment(const Vec2& s0, const Vec2& s1, const std::vector<Vec2>& poly, double eps, std::vector<Vec2>& out) {
  double t0 = 0.0, t1 = 1.0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const double f0 = side(a, b, s0), f1 = side(a, b, s1);
    if (f0 < -eps && f1 < -eps) return;
    if (f0 < -eps) t0 = std::max(t0, f0 / (f0 - f1));
    if (f1 < -eps) t1 = std::min(t1, f0 / (f0 - f1));
  }
  if (t0 > t1) return;
  out.push_back(s0 + t0 * (s1 - s0));
  out.push_back(s0 + t1 * (s1 - s0));
}

void intersect_segments(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1, double eps,
                        std::vector<Vec2>& out) {
  const Vec2 r = p1 - p0, w = q1 - q0;
  const double denom = cross(r, w);
  const double lr = r.norm(), lw = w.norm();
  if (std::abs(denom) > 1e-9 * lr * lw) {
    // Crossing edges: one point, if the crossing is on both (within eps).
    const double s = cross(q0 - p0, w) / denom, t = cross(q0 - p0, r) / denom;
    if (s * lr < -eps || (s - 1.0) * lr > eps || t * lw < -eps || (t - 1.0) * lw > eps) return;
    out.push_back(p0 + std::clamp(s, 0.0, 1.0) * r);
    return;
  }
  // Parallel: their common part if they are on one line.
  if (std::abs(cross(r, q0 - p0)) / lr > eps) return;
  const double a = (q0 - p0).dot(r) / (lr * lr), b = (q1 - p0).dot(r) / (lr * lr);
  const double lo = std::max(0.0, std::min(a, b)), hi = std::min(1.0, std::max(a, b));
  if ((hi - lo) * lr < -eps) return;
  out.push_back(p0 + lo * r);
  out.push_back(p0 + std::max(lo, hi) * r);
}

// Sutherland-Hodgman: the counter-clockwise polygon `subject` clipped by the
// counter-clockwise convex polygon `clip`.
void clip_polygon(const std::vector<Vec2>& subject, const std::vector<Vec2>& clip, double eps, ContactScratch& s,
                  std::vector<Vec2>& out) {
  s.clip_out = subject;
  for (size_t i = 0; i < clip.size() && !s.clip_out.empty(); ++i) {
    const Vec2& a = clip[i];
    const Vec2& b = clip[(i + 1) % clip.size()];
    std::swap(s.clip_in, s.clip_out);
    s.clip_out.clear();
    for (size_t k = 0; k < s.clip_in.size(); ++k) {
      const Vec2& cur = s.clip_in[k];
      const Vec2& next = s.clip_in[(k + 1) % s.clip_in.size()];
      const double fc = side(a, b, cur), fn = side(a, b, next);
      const bool cur_in = fc >= -eps, next_in = fn >= -eps;
      if (cur_in && next_in) {
        s.clip_out.push_back(next);
      } else if (cur_in) {
        s.clip_out.push_back(crossing(cur, next, fc, fn));
      } else if (next_in) {
        s.clip_out.push_back(crossing(cur, next, fc, fn));
        s.clip_out.push_back(next);
      }
    }
  }
  for (const Vec2& p : s.clip_out) out.push_back(p);
}

}  // namespace

void tangent_frame(const Vec3& n, Vec3& nx, Vec3& ny) {
  const Vec3 m = n.cwiseAbs();
  const int axis = (m.x() <= m.y() && m.x() <= m.z()) ? 0 : (m.y() <= m.z() ? 1 : 2);
  const Vec3 e = Vec3::Unit(axis);
  nx = (e - e.dot(n) * n).normalized();
  ny = n.cross(nx);
}

int find_contact_points(const PlacedPart& a, const PlacedPart& b, const SeparatingPlane& plane, double tolerance,
                        ContactScratch& scratch, std::vector<Contact>& out) {
  if (plane.distance > tolerance) return 0;
  Contact proto;
  proto.n = plane.n;
  tangent_frame(plane.n, proto.nx, proto.ny);
  proto.separation = plane.distance;
  proto.body_a = a.body;
  proto.part_a = a.part_index;
  proto.body_b = b.body;
  proto.part_b = b.part_index;
  // The 2-D frame's origin: the witnesses' midpoint, on the plane.
  const Vec3 mid = 0.5 * (plane.point_a + plane.point_b);
  const Frame frame{mid - (plane.n.dot(mid) - plane.d) * plane.n, proto.nx, proto.ny};

  feature(a, plane.n, tolerance, frame, scratch.clip_in);
  feature(b, -plane.n, tolerance, frame, scratch.clip_out);
  double extent = 0.0;
  for (const Vec2& p : scratch.clip_in) extent = std::max(extent, p.norm());
  for (const Vec2& p : scratch.clip_out) extent = std::max(extent, p.norm());
  // Points closer than this are one contact; it is far below any feature size.
  const double eps = 1e-9 * extent + 1e-15;
  convex_hull(scratch.clip_in, eps, scratch.hull_a);
  convex_hull(scratch.clip_out, eps, scratch.hull_b);

  const std::vector<Vec2>& pa = scratch.hull_a;
  const std::vector<Vec2>& pb = scratch.hull_b;
  std::vector<Vec2>& result = scratch.points;
  result.clear();
  if (pa.size() == 1 && pb.size() == 1) {
    result.push_back(0.5 * (pa[0] + pb[0]));
  } else if (pa.size() == 1) {
    result.push_back(pa[0]);
  } else if (pb.size() == 1) {
    result.push_back(pb[0]);
  } else if (pa.size() == 2 && pb.size() == 2) {
    intersect_segments(pa[0], pa[1], pb[0], pb[1], eps, result);
  } else if (pa.size() == 2) {
    clip_segment(pa[0], pa[1], pb, eps, result);
  } else if (pb.size() == 2) {
    clip_segment(pb[0], pb[1], pa, eps, result);
  } else {
    clip_polygon(pa, pb, eps, scratch, result);
  }
  // Coincident points (clipped vertices on the clip edges) count once.
  size_t n = 0;
  for (size_t i = 0; i < result.size(); ++i) {
    bool duplicate = false;
    for (size_t k = 0; k < n && !duplicate; ++k) duplicate = (result[i] - result[k]).norm() <= eps;
    if (!duplicate) result[n++] = result[i];
  }
  result.resize(n);
  if (result.empty()) result.push_back(Vec2::Zero());  // the witnesses' midpoint

  for (const Vec2& p : result) {
    Contact c = proto;
    c.point = frame.lift(p);
    out.push_back(c);
  }
  return static_cast<int>(result.size());
}

}  // namespace oba::collision
