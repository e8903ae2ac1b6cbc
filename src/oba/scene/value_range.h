// The ranges a scene's numbers must lie in, and the message for one that
// does not: the one rule that the JSON reader (field_reader.h) and the
// builder of definitions (scene_builder.h) both apply, so that a value is
// refused with the same words whether it came from a file or from code.
#pragma once

#include <string>

#include "oba/geometry/types.h"

namespace oba::scene {

// The range a number must lie in; every number must also be finite.
enum class Range {
  kAny,
  kPositive,     // > 0
  kNonNegative,  // >= 0
  kUnit,         // in [0, 1]
  kLength,       // in (0, kMaxLength]: a size of a shape
  kCoordinate,   // in [-kMaxLength, kMaxLength]: a point of a shape or of the world
  kSpeed,        // in [-kMaxSpeed, kMaxSpeed]: a coordinate of a velocity or an angular velocity
};

// Shapes larger than a thousand kilometres, or a thousand kilometres away,
// are typos; bounding them keeps Qhull's and the collision tests' products
// far from overflow, and leaves 1e-10 m of double precision everywhere.
inline constexpr double kMaxLength = 1e6;

// Faster than a hundred kilometres a second (or as many radians) is a typo;
// the bound keeps momenta and the QPs' vectors finite (a speed of 1e200
// overflows them) and a frame's motion within the coordinates' range.
inline constexpr double kMaxSpeed = 1e5;

// A number as messages write it: 17 significant digits, no more than needed.
std::string format_number(double v);

// Why `v` is not finite or lies outside `range` ("must be finite, got nan",
// "must be positive, got -1"), or empty when it is fine.
std::string range_problem(double v, Range range);
// The problem of the components of a quaternion [w, x, y, z], each finite,
// as a whole: why it is no rotation (zero), or empty.
std::string zero_quaternion_problem(const Eigen::Vector4d& wxyz);
// The rotation [w, x, y, z] stands for: normalised (a scene may write any
// non-zero multiple), the same bits from a file and from code.
Quat normalised_orientation(const Eigen::Vector4d& wxyz);
// The components of `q` in the order a scene file writes them, [w, x, y, z].
inline Eigen::Vector4d wxyz_of(const Quat& q) { return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()); }
// Why `q` is not a unit quaternion within 1e-6, or empty: a state written
// as it is read keeps its bits, so it must already be unit.
std::string unit_quaternion_problem(const Quat& q);

}  // namespace oba::scene
