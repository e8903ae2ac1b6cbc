// Conversions between unit quaternions, rotation matrices and rotation vectors.
#pragma once

#include <numbers>

#include "oba/geometry/types.h"

namespace oba {

// The rotation by angle |r| about axis r/|r| (the paper's rotation vector r).
// Exact for every angle; uses the series form near zero so that tiny
// perturbations Δr of the position update (section 3.1.4) lose no precision.
Quat quat_from_rotation_vector(const Vec3& r);

// The rotation by `radians` about `axis`, of any length but zero: a scene
// file's {"axis": [x, y, z], "radians": a} (or "degrees", through
// radians_from_degrees), read the same way wherever a scene is made.
Quat quat_from_axis_angle(const Vec3& axis, double radians);
constexpr double radians_from_degrees(double degrees) { return degrees * std::numbers::pi / 180.0; }

// The rotation vector of q with angle in [0, π]; q and -q give the same vector.
Vec3 rotation_vector_from_quat(const Quat& q);

// The skew-symmetric matrix [w]× with [w]× v = w × v.
Mat3 cross_matrix(const Vec3& w);

}  // namespace oba
