// Mass properties of solids of uniform density: volume, centre of mass and
// inertia tensor, computed exactly (closed forms, no sampling).
#pragma once

#include "oba/geometry/convex_polyhedron.h"
#include "oba/geometry/types.h"

namespace oba {

// The volume integrals of a solid: V = ∫dV, first moment h = ∫x dV and the
// second moment Σ = ∫x xᵀ dV, all about the origin of the solid's frame.
// They add over disjoint pieces and subtract for inclusion–exclusion, which
// is how compounds of overlapping parts get the mass of their union.
struct VolumeMoments {
  double volume = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();

  VolumeMoments& operator+=(const VolumeMoments& o);
  VolumeMoments operator*(double s) const;
};

struct MassProperties {
  double mass = 0.0;
  Vec3 center = Vec3::Zero();         // centre of mass in the solid's frame
  Mat3 inertia = Mat3::Zero();        // inertia tensor about the centre of mass
};

VolumeMoments polyhedron_moments(const ConvexPolyhedron& poly);
VolumeMoments sphere_moments(const Vec3& center, double radius);

// Mass, centre and the inertia tensor about the centre for density ρ.
MassProperties mass_properties(const VolumeMoments& moments, double density);

}  // namespace oba
