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

// The same force with at most three of the octagon's sides: `weight[h]` ≥ 0
// are the multipliers of the eight rows of one cone (15) or (25), whose
// normals share one component along n, so the force they make is fixed by
// Σ weight and the tangential Σ weight_h (cos(πh/4), sin(πh/4)). A contact
// at its cone's tip has all eight rows tight, and an interior-point method
// leaves all eight multipliers positive: a degenerate active set that an
// active-set guess cannot solve (eight rows on three variables). Rewritten
// on the fan triangle (side 0, side h, side h + 1) of the octagon that
// holds the tangential point, the force is the same and its rows are
// independent. Returns false (weights untouched) when the point lies outside
// the octagon (some weight negative).
bool sparsify_octagon_weights(double (&weight)[8]);

// cos(π/8): the ratio r/R of the octagon's inner to outer radius (Fig. 5).
inline constexpr double kCosPiOver8 = 0.92387953251128674;

}  // namespace oba
