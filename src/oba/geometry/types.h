// Vector and rotation types used everywhere in oba.
//
// Conventions (paper section 2.1): a body's orientation is a rotation R that
// takes body coordinates to world coordinates, q_world = R q_body + x. It is
// stored as a unit quaternion; the rotation vector r (axis times angle in
// radians, counter-clockwise) is used where the paper linearises rotations.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace oba {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

}  // namespace oba
