#include "oba/collision/critical_vertices.h"

namespace oba::collision {
namespace {

// Vertices of `p` with sign·(n·q − d) ≥ −w: the slab and the wrong side.
void collect(const PlacedPart& p, const Vec3& n, double d, double sign, double w, std::vector<int>& out) {
  out.clear();
  if (p.is_sphere()) {
    const double h = n.dot(p.world_center()) + sign * p.part->radius;
    if (sign * (h - d) >= -w) out.push_back(kSphereSupport);
    return;
  }
  // n·(R v + x) = (Rᵀn)·v + n·x: project in the body frame.
  const Vec3 nb = p.rotation.transpose() * n;
  const double threshold = sign * (d - n.dot(p.position)) - w;
  const auto& v = p.polyhedron().vertices();
  for (int i = 0; i < static_cast<int>(v.size()); ++i) {
    if (sign * nb.dot(v[static_cast<size_t>(i)]) >= threshold) out.push_back(i);
  }
}

}  // namespace

void find_critical_vertices(const PlacedPart& a, const PlacedPart& b, const SeparatingPlane& plane,
                            double slab_width, CriticalVertices& out) {
  collect(a, plane.n, plane.d, 1.0, slab_width, out.a);
  collect(b, plane.n, plane.d, -1.0, slab_width, out.b);
}

}  // namespace oba::collision
