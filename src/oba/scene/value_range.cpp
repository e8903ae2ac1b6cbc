#include "oba/scene/value_range.h"

#include <cmath>
#include <sstream>

namespace oba::scene {

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string range_problem(double v, Range range) {
  if (!std::isfinite(v)) return "must be finite, got " + format_number(v);
  switch (range) {
    case Range::kAny:
      return {};
    case Range::kPositive:
      return v > 0.0 ? std::string() : "must be positive, got " + format_number(v);
    case Range::kNonNegative:
      return v >= 0.0 ? std::string() : "must not be negative, got " + format_number(v);
    case Range::kUnit:
      return v >= 0.0 && v <= 1.0 ? std::string() : "must lie in [0, 1], got " + format_number(v);
    case Range::kLength:
      if (!(v > 0.0)) return "must be positive, got " + format_number(v);
      return v <= kMaxLength ? std::string()
                             : "must be at most " + format_number(kMaxLength) + " m, got " + format_number(v);
    case Range::kCoordinate:
      return std::abs(v) <= kMaxLength
                 ? std::string()
                 : "must lie within ±" + format_number(kMaxLength) + " m, got " + format_number(v);
    case Range::kSpeed:
      return std::abs(v) <= kMaxSpeed ? std::string()
                                      : "must lie within ±" + format_number(kMaxSpeed) + ", got " + format_number(v);
  }
  return {};
}

std::string zero_quaternion_problem(const Eigen::Vector4d& wxyz) {
  // stableNorm: a quaternion of tiny but non-zero components is still a rotation.
  const double norm = wxyz.stableNorm();
  if (norm > 0.0 && std::isfinite(norm)) return {};
  return "a quaternion must not be zero: it has no rotation to normalise to";
}

Quat normalised_orientation(const Eigen::Vector4d& wxyz) {
  const Eigen::Vector4d unit = wxyz / wxyz.stableNorm();
  return Quat(unit[0], unit[1], unit[2], unit[3]);
}

std::string unit_quaternion_problem(const Quat& q) {
  if (!q.coeffs().allFinite()) return "is not a unit quaternion [w, x, y, z]: it is not finite";
  const double norm = q.norm();
  if (std::abs(norm - 1.0) <= 1e-6) return {};
  return "is not a unit quaternion [w, x, y, z] within 1e-6: its norm is " + format_number(norm);
}

}  // namespace oba::scene
