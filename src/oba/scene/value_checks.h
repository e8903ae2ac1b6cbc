// The checks of values given in code (definitions, written states), each
// problem reported at its JSON pointer with the words the scene file reader
// uses for the same value (value_range.h): scene_builder.cpp and
// shape_builder.cpp check their definitions through it.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "oba/geometry/pose.h"
#include "oba/scene/diagnostics.h"
#include "oba/scene/value_range.h"

namespace oba::scene {

// Checks of the members of one entry at `pointer`; ok() says whether all
// were fine. Every problem is reported, each coordinate of a vector its own.
class ValueChecks {
 public:
  ValueChecks(Diagnostics& d, std::string pointer) : d_(d), pointer_(std::move(pointer)) {}

  bool number(std::string_view key, double v, Range range) { return report(key, range_problem(v, range)); }
  bool vec3(std::string_view key, const Vec3& v, Range range) {
    bool fine = true;
    for (size_t i = 0; i < 3; ++i) {
      fine = report_at(child_pointer(pointer(key), i), range_problem(v[static_cast<int>(i)], range)) && fine;
    }
    return fine;
  }
  bool integer(std::string_view key, int v, int min, int max) {
    if (v >= min && v <= max) return true;
    return report(key, "must be an integer between " + std::to_string(min) + " and " + std::to_string(max) +
                           ", got " + std::to_string(v));
  }
  // `q` normalised, as a scene file's quaternion is; nothing (reported) when
  // a component is not finite or all are zero. One that is unit to rounding
  // is kept as it is, so that a file's quaternion, normalised by its reader,
  // keeps its bits.
  std::optional<Quat> orientation(std::string_view key, const Quat& q) {
    const Eigen::Vector4d wxyz = wxyz_of(q);
    bool fine = true;
    for (size_t i = 0; i < 4; ++i) {
      fine = report_at(child_pointer(pointer(key), i), range_problem(wxyz[static_cast<int>(i)], Range::kAny)) && fine;
    }
    if (!fine || !report(key, zero_quaternion_problem(wxyz))) return std::nullopt;
    if (std::abs(wxyz.stableNorm() - 1.0) <= 1e-12) return q;
    return normalised_orientation(wxyz);
  }
  // The pose with its orientation normalised; checks its position too.
  std::optional<Pose> pose(const Pose& given) {
    const bool position = vec3("position", given.position, Range::kCoordinate);
    const std::optional<Quat> q = orientation("orientation", given.orientation);
    if (!position || !q) return std::nullopt;
    return Pose{given.position, *q};
  }
  // Reports `problem` (when not empty) at the member `key` ("" for the entry itself).
  bool report(std::string_view key, const std::string& problem) {
    return report_at(key.empty() ? pointer_ : pointer(key), problem);
  }

  const std::string& pointer() const { return pointer_; }
  std::string pointer(std::string_view key) const { return child_pointer(pointer_, key); }
  bool ok() const { return ok_; }

 private:
  bool report_at(const std::string& at, const std::string& problem) {
    if (problem.empty()) return true;
    d_.error(at, problem);
    return ok_ = false;
  }

  Diagnostics& d_;
  std::string pointer_;
  bool ok_ = true;
};

}  // namespace oba::scene
