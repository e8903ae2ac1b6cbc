#include "oba/geometry/convex_polyhedron.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include <cstdio>
#include <cstdlib>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace oba {
namespace {

std::string format_point(const Vec3& p) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

double cloud_size(std::span<const Vec3> points) {
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

// Orders a face's vertices counter-clockwise about its outward normal.
void order_face(PolyhedronFace& face, const std::vector<Vec3>& vertices) {
  Vec3 centre = Vec3::Zero();
  for (int v : face.vertices) centre += vertices[v];
  centre /= static_cast<double>(face.vertices.size());
  const Vec3 u = (vertices[face.vertices[0]] - centre).normalized();
  const Vec3 w = face.normal.cross(u);
  std::vector<std::pair<double, int>> by_angle;
  for (int v : face.vertices) {
    const Vec3 d = vertices[v] - centre;
    by_angle.emplace_back(std::atan2(d.dot(w), d.dot(u)), v);
  }
  std::sort(by_angle.begin(), by_angle.end());
  for (size_t i = 0; i < by_angle.size(); ++i) face.vertices[i] = by_angle[i].second;
}

}  // namespace

Result<ConvexPolyhedron> ConvexPolyhedron::from_points(std::span<const Vec3> points,
                                                       double duplicate_tolerance) {
  if (points.size() < 4) {
    return Error{"a convex polyhedron needs at least 4 points, got " + std::to_string(points.size())};
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return Error{"point " + std::to_string(i) + " is not finite"};
    }
  }
  const double size = cloud_size(points);
  if (size <= 0.0) return Error{"all points coincide"};
  // Sorting by x finds every pair closer than the tolerance in O(n log n + k).
  const double eps = duplicate_tolerance * size;
  std::vector<int> order(points.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return points[a].x() < points[b].x(); });
  for (size_t i = 0; i < order.size(); ++i) {
    for (size_t j = i + 1; j < order.size() && points[order[j]].x() - points[order[i]].x() <= eps; ++j) {
      if ((points[order[i]] - points[order[j]]).norm() <= eps) {
        const int a = std::min(order[i], order[j]), b = std::max(order[i], order[j]);
        return Error{"points " + std::to_string(a) + " and " + std::to_string(b) +
                     " are duplicates: both at " + format_point(points[a])};
      }
    }
  }
  return build_hull(points);
}

Result<ConvexPolyhedron> ConvexPolyhedron::build_hull(std::span<const Vec3> points) {
  std::vector<double> coords;
  coords.reserve(points.size() * 3);
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});

  // Qhull's reentrant C interface (its C++ wrapper does not compile as
  // C++20). Messages go to a memory stream so that nothing is printed.
  char* messages = nullptr;
  size_t message_size = 0;
  FILE* errors = open_memstream(&messages, &message_size);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors);
  char options[] = "qhull";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, options,
                                  nullptr, errors);
  ConvexPolyhedron poly;
  if (status == 0) {
    std::map<int, int> vertex_of_point;  // Qhull point id -> our vertex index
    for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr; facet = facet->next) {
      PolyhedronFace face;
      face.normal = Vec3(facet->normal[0], facet->normal[1], facet->normal[2]).normalized();
      for (void** v = &facet->vertices->e[0].p; *v != nullptr; ++v) {
        const int id = qh_pointid(qh, static_cast<vertexT*>(*v)->point);
        auto [it, inserted] = vertex_of_point.emplace(id, static_cast<int>(poly.vertices_.size()));
        if (inserted) poly.vertices_.push_back(points[id]);
        face.vertices.push_back(it->second);
      }
      poly.faces_.push_back(std::move(face));
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int long_left = 0, long_total = 0;
  qh_memfreeshort(qh, &long_left, &long_total);
  std::fclose(errors);
  const std::string what = messages != nullptr ? std::string(messages, message_size) : std::string();
  std::free(messages);
  if (status != 0) {
    // qh_ERRsingular is the degenerate cloud: coplanar or collinear points.
    if (status == qh_ERRsingular || what.find("QH6154") != std::string::npos) {
      return Error{"the points are coplanar or collinear: their hull has no volume"};
    }
    return Error{"Qhull could not build the hull: " + what.substr(0, what.find('\n'))};
  }

  for (PolyhedronFace& face : poly.faces_) {
    order_face(face, poly.vertices_);
    // The plane through the face's vertices, averaged, so that every vertex
    // lies on it to rounding whatever Qhull's merging did.
    double sum = 0.0;
    for (int v : face.vertices) sum += face.normal.dot(poly.vertices_[v]);
    face.offset = sum / static_cast<double>(face.vertices.size());
  }

  // Each edge is shared by exactly two faces of a closed convex surface.
  std::map<std::pair<int, int>, int> edge_index;
  for (int f = 0; f < static_cast<int>(poly.faces_.size()); ++f) {
    const auto& fv = poly.faces_[f].vertices;
    for (size_t i = 0; i < fv.size(); ++i) {
      const int a = fv[i], b = fv[(i + 1) % fv.size()];
      const auto key = std::minmax(a, b);
      auto [it, inserted] = edge_index.emplace(key, static_cast<int>(poly.edges_.size()));
      if (inserted) {
        poly.edges_.push_back(PolyhedronEdge{key.first, key.second, f, -1});
      } else {
        poly.edges_[it->second].right = f;
      }
    }
  }
  for (const PolyhedronEdge& e : poly.edges_) {
    if (e.right < 0) return Error{"Qhull returned an open surface (a numerically degenerate cloud)"};
  }

  // A hull thinner than rounding is a flat cloud that Qhull did not flag.
  const double size = cloud_size(points);
  double min_width = std::numeric_limits<double>::infinity();
  for (const PolyhedronFace& face : poly.faces_) {
    double depth = 0.0;
    for (const Vec3& v : poly.vertices_) depth = std::max(depth, face.offset - face.normal.dot(v));
    min_width = std::min(min_width, depth);
  }
  if (min_width <= 1e-9 * size) {
    return Error{"the points are coplanar or collinear: their hull has no volume"};
  }
  return poly;
}

ConvexPolyhedron ConvexPolyhedron::box(const Vec3& h) {
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  return from_points(corners).value();
}

ConvexPolyhedron ConvexPolyhedron::prism(int sides, double radius, double half_height) {
  std::vector<Vec3> corners;
  for (int i = 0; i < sides; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / sides;
    const double x = radius * std::cos(angle), y = radius * std::sin(angle);
    corners.emplace_back(x, y, -half_height);
    corners.emplace_back(x, y, half_height);
  }
  return from_points(corners).value();
}

int ConvexPolyhedron::support_vertex(const Vec3& direction) const {
  int best = 0;
  double best_dot = vertices_[0].dot(direction);
  for (int i = 1; i < static_cast<int>(vertices_.size()); ++i) {
    const double d = vertices_[i].dot(direction);
    if (d > best_dot) {
      best_dot = d;
      best = i;
    }
  }
  return best;
}

ConvexPolyhedron ConvexPolyhedron::transformed(const Pose& pose) const {
  ConvexPolyhedron moved = *this;
  for (Vec3& v : moved.vertices_) v = pose.apply(v);
  for (PolyhedronFace& f : moved.faces_) {
    f.normal = pose.rotate(f.normal);
    f.offset += f.normal.dot(pose.position);
  }
  return moved;
}

ConvexPolyhedron ConvexPolyhedron::clipped(const Vec3& n, double offset) const {
  std::vector<Vec3> kept;
  bool all_inside = true;
  for (const Vec3& v : vertices_) {
    if (n.dot(v) <= offset) {
      kept.push_back(v);
    } else {
      all_inside = false;
    }
  }
  if (all_inside) return *this;
  for (const PolyhedronEdge& e : edges_) {
    const double da = n.dot(vertices_[e.a]) - offset, db = n.dot(vertices_[e.b]) - offset;
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
      const double t = da / (da - db);
      kept.push_back(vertices_[e.a] + t * (vertices_[e.b] - vertices_[e.a]));
    }
  }
  if (kept.size() < 4) return ConvexPolyhedron{};
  Result<ConvexPolyhedron> hull = build_hull(kept);
  return hull.ok() ? std::move(hull).value() : ConvexPolyhedron{};
}

}  // namespace oba
