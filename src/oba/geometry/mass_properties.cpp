#include "oba/geometry/mass_properties.h"

#include <numbers>

namespace oba {

VolumeMoments& VolumeMoments::operator+=(const VolumeMoments& o) {
  volume += o.volume;
  first += o.first;
  second += o.second;
  return *this;
}

VolumeMoments VolumeMoments::operator*(double s) const {
  return VolumeMoments{volume * s, first * s, second * s};
}

VolumeMoments polyhedron_moments(const ConvexPolyhedron& poly) {
  // Decompose into tetrahedra (o, a, b, c) fanned from a point o inside the
  // hull over each face's triangle fan. For the tetrahedron with edge matrix
  // E = [a-o, b-o, c-o] and J = det E: V = J/6, and over the tetrahedron
  // with corners at 0, a', b', c' the second moment is J/120 · E (1 + 11ᵀ) Eᵀ;
  // the shift to o uses the parallel-axis form of the moments.
  VolumeMoments m;
  if (poly.empty()) return m;
  Vec3 o = Vec3::Zero();
  for (const Vec3& v : poly.vertices()) o += v;
  o /= static_cast<double>(poly.vertices().size());
  Mat3 canonical;
  canonical << 2, 1, 1, 1, 2, 1, 1, 1, 2;
  VolumeMoments local;  // about o
  for (const PolyhedronFace& face : poly.faces()) {
    const Vec3& a = poly.vertices()[face.vertices[0]];
    for (size_t i = 1; i + 1 < face.vertices.size(); ++i) {
      const Vec3& b = poly.vertices()[face.vertices[i]];
      const Vec3& c = poly.vertices()[face.vertices[i + 1]];
      Mat3 e;
      e.col(0) = a - o;
      e.col(1) = b - o;
      e.col(2) = c - o;
      const double j = e.determinant();
      local.volume += j / 6.0;
      local.first += j / 24.0 * (e.col(0) + e.col(1) + e.col(2));
      local.second += j / 120.0 * e * canonical * e.transpose();
    }
  }
  // ∫x xᵀ = ∫(o + y)(o + y)ᵀ = V o oᵀ + o h_yᵀ + h_y oᵀ + Σ_y.
  m.volume = local.volume;
  m.first = local.volume * o + local.first;
  m.second = local.volume * o * o.transpose() + o * local.first.transpose() +
             local.first * o.transpose() + local.second;
  return m;
}

VolumeMoments sphere_moments(const Vec3& center, double radius) {
  const double r2 = radius * radius;
  const double v = 4.0 / 3.0 * std::numbers::pi * r2 * radius;
  // About its centre a ball has Σ = V r²/5 · 1.
  return VolumeMoments{v, v * center, v * r2 / 5.0 * Mat3::Identity() + v * center * center.transpose()};
}

MassProperties mass_properties(const VolumeMoments& m, double density) {
  MassProperties p;
  p.mass = density * m.volume;
  p.center = m.first / m.volume;
  const Mat3 sigma = density * (m.second - m.volume * p.center * p.center.transpose());
  p.inertia = sigma.trace() * Mat3::Identity() - sigma;
  return p;
}

}  // namespace oba
