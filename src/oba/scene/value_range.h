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
};

// Shapes larger than a thousand kilometres, or a thousand kilometres away,
// are typos; bounding them keeps Qhull's and the collision tests' products
// far from overflow, and leaves 1e-10 m of double precision everywhere.
inline constexpr double kMaxLength = 1e6;

// A number as messages write it: 17 significant digits, no more than needed.
std::string format_number(double v);

// Why `v` is not finite or lies outside `range` ("must be finite, got nan",
// "must be positive, got -1"), or empty when it is fine.
std::string range_problem(double v, Range range);
// The same for each coordinate of `v`: the first problem, prefixed by the
// coordinate's index ("2: must be finite, got inf"), or empty.
std::string range_problem(const Vec3& v, Range range);

}  // namespace oba::scene
