#include "oba/geometry/shape.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace oba {
namespace {

// The intersection of two convex polyhedra: `a` clipped by every face of `b`.
ConvexPolyhedron intersect(const ConvexPolyhedron& a, const ConvexPolyhedron& b) {
  ConvexPolyhedron result = a;
  for (const PolyhedronFace& face : b.faces()) {
    result = result.clipped(face.normal, face.offset);
    if (result.empty()) break;
  }
  return result;
}

// Adds (-1)^(depth) · moments of every non-empty intersection of `current`
// with parts after `next`: inclusion–exclusion, pruned at empty intersections
// so that parts that do not overlap cost nothing.
void add_intersections(const std::vector<const ConvexPolyhedron*>& polys, const ConvexPolyhedron& current,
                       size_t next, double sign, VolumeMoments& total) {
  for (size_t j = next; j < polys.size(); ++j) {
    ConvexPolyhedron both = intersect(current, *polys[j]);
    if (both.empty()) continue;
    total += polyhedron_moments(both) * -sign;
    add_intersections(polys, both, j + 1, -sign, total);
  }
}

bool sphere_overlaps(const ConvexPart& sphere, const ConvexPart& other) {
  if (other.is_sphere()) {
    return (sphere.center - other.center).norm() < sphere.radius + other.radius;
  }
  // Separated if some face plane has the ball wholly outside it. This test is
  // conservative near edges and corners: a ball there is reported as
  // overlapping although it may not be.
  for (const PolyhedronFace& f : other.polyhedron.faces()) {
    if (f.normal.dot(sphere.center) - f.offset >= sphere.radius) return false;
  }
  return true;
}

// Extreme points of a part for the diameter: the vertices of a polyhedron;
// for a sphere its centre, with its radius added to every distance.
struct ExtremePoint {
  Vec3 point;
  double pad;
};

}  // namespace

Result<Shape> Shape::build(std::vector<ConvexPart> parts) {
  if (parts.empty()) return Error{"a shape needs at least one convex part"};
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!parts[i].is_sphere()) continue;
    if (!(parts[i].radius > 0.0) || !std::isfinite(parts[i].radius) || !parts[i].center.allFinite()) {
      return Error{"part " + std::to_string(i) + ": a sphere needs a finite positive radius"};
    }
    for (size_t j = 0; j < parts.size(); ++j) {
      if (j != i && sphere_overlaps(parts[i], parts[j])) {
        return Error{"part " + std::to_string(i) + ": a sphere may not overlap another part of its compound (part " +
                     std::to_string(j) + ")"};
      }
    }
  }

  VolumeMoments total;
  std::vector<const ConvexPolyhedron*> polys;
  for (const ConvexPart& part : parts) {
    if (part.is_sphere()) {
      total += sphere_moments(part.center, part.radius);
    } else {
      polys.push_back(&part.polyhedron);
    }
  }
  for (size_t i = 0; i < polys.size(); ++i) {
    total += polyhedron_moments(*polys[i]);
    add_intersections(polys, *polys[i], i + 1, 1.0, total);
  }

  Shape shape;
  shape.center_ = total.first / total.volume;
  const Vec3 c = shape.center_;
  shape.moments_.volume = total.volume;
  shape.moments_.second = total.second - total.volume * c * c.transpose();

  // Move the parts into the body frame, whose origin is the centre of mass.
  std::vector<ExtremePoint> extremes;
  for (ConvexPart& part : parts) {
    if (part.is_sphere()) {
      part.center -= c;
      extremes.push_back({part.center, part.radius});
    } else {
      part.polyhedron = part.polyhedron.transformed(Pose{-c, Quat::Identity()});
      for (const Vec3& v : part.polyhedron.vertices()) extremes.push_back({v, 0.0});
    }
  }
  for (size_t i = 0; i < extremes.size(); ++i) {
    shape.radius_ = std::max(shape.radius_, extremes[i].point.norm() + extremes[i].pad);
    for (size_t j = i; j < extremes.size(); ++j) {
      const double pad = i == j ? 2.0 * extremes[i].pad : extremes[i].pad + extremes[j].pad;
      shape.diameter_ = std::max(shape.diameter_, (extremes[i].point - extremes[j].point).norm() + pad);
    }
  }
  shape.parts_ = std::move(parts);
  return shape;
}

MassProperties Shape::mass_properties(double density) const {
  MassProperties p;
  p.mass = density * moments_.volume;
  const Mat3 sigma = density * moments_.second;
  p.inertia = sigma.trace() * Mat3::Identity() - sigma;
  return p;
}

}  // namespace oba
