// Free flight: where a body's Newtonian trajectory takes it in one frame when
// nothing touches it (section 3.1: the target position and orientation).
//
// Translation is the parabola x + v Δt + ½ a Δt², exact for constant
// acceleration. Rotation is torque-free: the world angular momentum l is
// constant, ω = R I⁻¹ Rᵀ l changes as the body turns, so an asymmetric body
// tumbles (it must not spin at constant ω). The orientation is integrated by
// classical Runge-Kutta in sub-steps of at most 0.01 rad, then projected back
// onto the energy surface: a rotation of the body by the tiny angle that
// returns ½ lᵀω to its initial value. |l| and l itself are exact by
// construction, the energy to rounding, the orientation to O(h⁴).
#pragma once

#include "oba/geometry/types.h"
#include "oba/world/body.h"

namespace oba {

// The orientation after `dt` of a torque-free body with world angular
// momentum `l` and body-frame inverse inertia `inv_inertia`.
Quat torque_free_orientation(const Quat& q, const Vec3& l, const Mat3& inv_inertia, double dt);

// The target pose of a dynamic body one frame ahead under its acceleration
// (body.a, body.alpha: gravity alone in free flight; section 3.2.2's
// accelerations where contacts act).
Pose free_flight_target(const Body& body, double dt);

// Moves a dynamic body along its free trajectory for `dt`: pose to the
// target, momenta to p + m a Δt and l + I α Δt.
void advance_free_flight(Body& body, double dt);

}  // namespace oba
