#include "oba/geometry/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace oba {
namespace {

TEST(Rotation, VectorRoundTripsThroughQuaternion) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    Vec3 r(u(rng), u(rng), u(rng));
    if (r.norm() >= std::numbers::pi) continue;  // beyond π the vector is not unique
    const Vec3 back = rotation_vector_from_quat(quat_from_rotation_vector(r));
    EXPECT_LT((back - r).norm(), 1e-12 * std::max(1.0, r.norm()));
  }
}

TEST(Rotation, SmallAnglesKeepFullPrecision) {
  const Vec3 r(1e-12, -2e-12, 3e-13);
  const Vec3 back = rotation_vector_from_quat(quat_from_rotation_vector(r));
  EXPECT_LT((back - r).norm(), 1e-24);
}

TEST(Rotation, QuaternionMatchesAngleAxis) {
  const Vec3 axis = Vec3(1, 2, -0.5).normalized();
  const double angle = 1.3;
  const Quat q = quat_from_rotation_vector(angle * axis);
  const Quat expected(Eigen::AngleAxisd(angle, axis));
  EXPECT_LT((q.toRotationMatrix() - expected.toRotationMatrix()).norm(), 1e-14);
}

TEST(Rotation, NegatedQuaternionGivesSameVector) {
  const Quat q = quat_from_rotation_vector(Vec3(0.3, -0.2, 0.9));
  Quat minus_q = q;
  minus_q.coeffs() = -q.coeffs();
  EXPECT_LT((rotation_vector_from_quat(q) - rotation_vector_from_quat(minus_q)).norm(), 1e-14);
}

TEST(Rotation, CrossMatrixIsCrossProduct) {
  const Vec3 w(0.5, -1.5, 2.0), v(3.0, 0.25, -1.0);
  EXPECT_LT((cross_matrix(w) * v - w.cross(v)).norm(), 1e-15);
}

}  // namespace
}  // namespace oba
