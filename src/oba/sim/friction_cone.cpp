#include "oba/sim/friction_cone.h"

#include <algorithm>

#include <Eigen/Dense>

namespace oba {

bool sparsify_octagon_weights(double (&weight)[8]) {
  static constexpr double kTolerance = 1e-12;
  double sum = 0.0;
  Eigen::Vector2d tangential = Eigen::Vector2d::Zero();
  Eigen::Vector2d corner[8];
  collision::Contact frame;  // nx, ny the unit axes: the octagon in its own coordinates
  for (int h = 0; h < 8; ++h) {
    const Vec3 d = cone_side_direction(frame, h);
    corner[h] = d.head<2>();
    sum += weight[h];
    tangential += weight[h] * corner[h];
  }
  if (sum <= 0.0) return false;
  const Eigen::Vector2d p = tangential / sum;
  for (int h = 1; h < 7; ++h) {
    // Barycentric coordinates of p in the triangle (corner 0, h, h + 1).
    Eigen::Matrix2d edges;
    edges << corner[h] - corner[0], corner[h + 1] - corner[0];
    const Eigen::Vector2d w = edges.inverse() * (p - corner[0]);
    const double w0 = 1.0 - w.x() - w.y();
    if (w.x() < -kTolerance || w.y() < -kTolerance || w0 < -kTolerance) continue;
    for (double& x : weight) x = 0.0;
    weight[0] = sum * std::max(0.0, w0);
    weight[h] = sum * std::max(0.0, w.x());
    weight[h + 1] = sum * std::max(0.0, w.y());
    return true;
  }
  return false;
}

}  // namespace oba
