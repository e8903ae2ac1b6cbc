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
  }
  return {};
}

std::string range_problem(const Vec3& v, Range range) {
  for (int i = 0; i < 3; ++i) {
    const std::string problem = range_problem(v[i], range);
    if (!problem.empty()) return std::to_string(i) + ": " + problem;
  }
  return {};
}

}  // namespace oba::scene
