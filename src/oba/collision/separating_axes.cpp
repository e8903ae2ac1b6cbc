#include "oba/collision/separating_axes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace oba::collision {
namespace {

constexpr double kAbandoned = -std::numeric_limits<double>::infinity();

void place(const PlacedPart& p, std::vector<Vec3>& vertices, std::vector<Vec3>& normals,
           std::vector<double>& offsets, std::vector<Vec3>& arcs, double normal_sign) {
  const ConvexPolyhedron& poly = p.polyhedron();
  vertices.resize(poly.vertices().size());
  for (size_t i = 0; i < vertices.size(); ++i) vertices[i] = p.to_world(poly.vertices()[i]);
  normals.resize(poly.faces().size());
  offsets.resize(poly.faces().size());
  for (size_t f = 0; f < normals.size(); ++f) {
    normals[f] = p.rotation * poly.faces()[f].normal;
    offsets[f] = poly.faces()[f].offset + normals[f].dot(p.position);
  }
  arcs.resize(poly.edges().size());
  for (size_t e = 0; e < arcs.size(); ++e) {
    const PolyhedronEdge& edge = poly.edges()[e];
    const Vec3 u = normal_sign * normals[static_cast<size_t>(edge.left)];
    const Vec3 w = normal_sign * normals[static_cast<size_t>(edge.right)];
    arcs[e] = w.cross(u);
  }
}

// The Gauss-map arcs of an edge of A (normals a, b) and of an edge of −B
// (negated normals c, d) cross: the edge pair spans a face of M.
bool arcs_cross(const Vec3& a, const Vec3& b, const Vec3& b_cross_a, const Vec3& c, const Vec3& d,
                const Vec3& d_cross_c) {
  const double cba = c.dot(b_cross_a), dba = d.dot(b_cross_a);
  const double adc = a.dot(d_cross_c), bdc = b.dot(d_cross_c);
  return cba * dba < 0.0 && adc * bdc < 0.0 && cba * bdc > 0.0;
}

struct Bounds {
  Vec3 lo, hi;
};

Bounds bounds(const std::vector<Vec3>& points) {
  Bounds b{points[0], points[0]};
  for (const Vec3& p : points) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

// Indices of the edges whose boxes meet `box` grown by `reach`, in order.
void near_edges(const std::vector<PolyhedronEdge>& edges, const std::vector<Vec3>& vertices, const Bounds& box,
                double reach, std::vector<int>& out) {
  out.clear();
  const Vec3 lo = box.lo.array() - reach, hi = box.hi.array() + reach;
  for (int e = 0; e < static_cast<int>(edges.size()); ++e) {
    const Vec3& p = vertices[static_cast<size_t>(edges[static_cast<size_t>(e)].a)];
    const Vec3& q = vertices[static_cast<size_t>(edges[static_cast<size_t>(e)].b)];
    if ((p.cwiseMax(q).array() >= lo.array()).all() && (p.cwiseMin(q).array() <= hi.array()).all()) out.push_back(e);
  }
}

class Evaluator {
 public:
  Evaluator(const PlacedPart& a, const PlacedPart& b, const SatScratch& s) : a_(a), b_(b), s_(s) {
    centroid_a_ = Vec3::Zero();
    for (const Vec3& v : s.vertices_a) centroid_a_ += v;
    centroid_a_ /= static_cast<double>(s.vertices_a.size());
  }

  // s along axis (kind, i, j), or kAbandoned once it is certainly below
  // `bound` (or the axis is degenerate). `n` receives the axis.
  double evaluate(int kind, int i, int j, double bound, Vec3& n) const {
    if (kind == 0) {
      n = s_.normals_a[static_cast<size_t>(i)];
      return min_over(s_.vertices_b, n, s_.offsets_a[static_cast<size_t>(i)], bound);
    }
    if (kind == 1) {
      const Vec3& m = s_.normals_b[static_cast<size_t>(j)];
      n = -m;
      return min_over(s_.vertices_a, m, s_.offsets_b[static_cast<size_t>(j)], bound);
    }
    const PolyhedronEdge& ea = a_.polyhedron().edges()[static_cast<size_t>(i)];
    const PolyhedronEdge& eb = b_.polyhedron().edges()[static_cast<size_t>(j)];
    const Vec3& pa = s_.vertices_a[static_cast<size_t>(ea.a)];
    const Vec3 da = s_.vertices_a[static_cast<size_t>(ea.b)] - pa;
    const Vec3 db = s_.vertices_b[static_cast<size_t>(eb.b)] - s_.vertices_b[static_cast<size_t>(eb.a)];
    Vec3 u = da.cross(db);
    const double uu = u.squaredNorm();
    if (uu <= 1e-18 * da.squaredNorm() * db.squaredNorm()) return kAbandoned;  // parallel edges
    u /= std::sqrt(uu);
    if (u.dot(pa - centroid_a_) < 0.0) u = -u;  // outward from A
    n = u;
    double max_a = -std::numeric_limits<double>::infinity();
    for (const Vec3& q : s_.vertices_a) max_a = std::max(max_a, u.dot(q));
    return min_over(s_.vertices_b, u, max_a, bound);
  }

 private:
  // min_q n·q − offset over `vertices`, abandoned below `bound`.
  static double min_over(const std::vector<Vec3>& vertices, const Vec3& n, double offset, double bound) {
    double m = std::numeric_limits<double>::infinity();
    for (const Vec3& q : vertices) {
      m = std::min(m, n.dot(q));
      if (m - offset < bound) return kAbandoned;
    }
    return m - offset;
  }

  const PlacedPart& a_;
  const PlacedPart& b_;
  const SatScratch& s_;
  Vec3 centroid_a_;
};

}  // namespace

SatResult max_separation_axis(const PlacedPart& a, const PlacedPart& b, SatCache& cache, SatScratch& scratch) {
  place(a, scratch.vertices_a, scratch.normals_a, scratch.offsets_a, scratch.arcs_a, 1.0);
  place(b, scratch.vertices_b, scratch.normals_b, scratch.offsets_b, scratch.arcs_b, -1.0);
  const Evaluator eval(a, b, scratch);

  double bound = kAbandoned;
  Vec3 axis = Vec3::Zero();
  if (cache.kind >= 0) bound = eval.evaluate(cache.kind, cache.i, cache.j, kAbandoned, axis);

  SatResult best;
  best.separation = kAbandoned;
  SatCache winner;
  auto consider = [&](int kind, int i, int j) {
    const double s = eval.evaluate(kind, i, j, std::max(bound, best.separation), axis);
    if (s > best.separation) {
      best.separation = s;
      best.n = axis;
      winner = SatCache{kind, i, j};
    }
  };
  const int fa = static_cast<int>(scratch.normals_a.size()), fb = static_cast<int>(scratch.normals_b.size());
  for (int f = 0; f < fa; ++f) consider(0, f, 0);
  for (int f = 0; f < fb; ++f) consider(1, 0, f);
  // Only edges near the other part can span the winning Minkowski face: the
  // origin's nearest point on that face is b − a with a on A's edge, b on
  // B's, |b − a| = depth ≤ D, the depth that the best axis so far allows. So
  // an edge whose box misses the other part's box grown by D is skipped.
  // (A valid bound prunes only axes that cannot win, so warm = cold.)
  const auto& edges_a = a.polyhedron().edges();
  const auto& edges_b = b.polyhedron().edges();
  const Bounds box_a = bounds(scratch.vertices_a), box_b = bounds(scratch.vertices_b);
  const double reach = std::max(0.0, -std::max(bound, best.separation)) +
                       1e-9 * ((box_a.hi - box_a.lo).norm() + (box_b.hi - box_b.lo).norm());
  near_edges(edges_a, scratch.vertices_a, box_b, reach, scratch.near_a);
  near_edges(edges_b, scratch.vertices_b, box_a, reach, scratch.near_b);
  for (int i : scratch.near_a) {
    const PolyhedronEdge& ea = edges_a[static_cast<size_t>(i)];
    const Vec3& na = scratch.normals_a[static_cast<size_t>(ea.left)];
    const Vec3& nb = scratch.normals_a[static_cast<size_t>(ea.right)];
    for (int j : scratch.near_b) {
      const PolyhedronEdge& eb = edges_b[static_cast<size_t>(j)];
      const Vec3 nc = -scratch.normals_b[static_cast<size_t>(eb.left)];
      const Vec3 nd = -scratch.normals_b[static_cast<size_t>(eb.right)];
      if (arcs_cross(na, nb, scratch.arcs_a[static_cast<size_t>(i)], nc, nd, scratch.arcs_b[static_cast<size_t>(j)])) {
        consider(2, i, j);
      }
    }
  }
  if (best.separation == kAbandoned && bound != kAbandoned) {
    // The cached axis bounded everything away (it is no longer a face of M,
    // possible only for separated pairs): start again without a bound.
    cache = SatCache{};
    return max_separation_axis(a, b, cache, scratch);
  }
  cache = winner;
  return best;
}

}  // namespace oba::collision
