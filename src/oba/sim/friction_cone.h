// The regular octagon that linearises the circular cones of section 3.2:
// the friction cone of the impulses (15)-(16) and the acceleration cone (25).
#pragma once

#include "oba/collision/contact_points.h"

namespace oba {

// Direction of side h = 0..7 in the contact's tangent plane:
// cos(πh/4) nx + sin(πh/4) ny.
inline Vec3 cone_side_direction(const collision::Contact& c, int h) {
  static constexpr double kCos[8] = {1.0, 0.70710678118654752, 0.0, -0.70710678118654752,
                                     -1.0, -0.70710678118654752, 0.0, 0.70710678118654752};
  static constexpr double kSin[8] = {0.0, 0.70710678118654752, 1.0, 0.70710678118654752,
                                     0.0, -0.70710678118654752, -1.0, -0.70710678118654752};
  return kCos[h] * c.nx + kSin[h] * c.ny;
}

// cos(π/8): the ratio r/R of the octagon's inner to outer radius (Fig. 5).
inline constexpr double kCosPiOver8 = 0.92387953251128674;

}  // namespace oba
