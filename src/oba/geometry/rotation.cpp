#include "oba/geometry/rotation.h"

#include <cmath>

namespace oba {

Quat quat_from_rotation_vector(const Vec3& r) {
  const double angle = r.norm();
  const double half = 0.5 * angle;
  // sin(half)/angle, with its Taylor series where the division would lose bits.
  const double s = angle < 1e-4 ? 0.5 - angle * angle / 48.0 : std::sin(half) / angle;
  return Quat(std::cos(half), s * r.x(), s * r.y(), s * r.z());
}

Quat quat_from_axis_angle(const Vec3& axis, double radians) {
  return Quat(Eigen::AngleAxisd(radians, axis / axis.stableNorm()));
}

Vec3 rotation_vector_from_quat(const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // take the shorter way round
  const Vec3 v = q.vec();
  const double sin_half = v.norm();
  const double angle = 2.0 * std::atan2(sin_half, q.w());
  // angle / sin(half), again with its series for small angles.
  const double k = sin_half < 1e-8 ? 2.0 / q.w() : angle / sin_half;
  return k * v;
}

Mat3 cross_matrix(const Vec3& w) {
  Mat3 m;
  m << 0.0, -w.z(), w.y(),
       w.z(), 0.0, -w.x(),
       -w.y(), w.x(), 0.0;
  return m;
}

}  // namespace oba
