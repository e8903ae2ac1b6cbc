// The shape of a body: a rigid union of convex parts with the mass properties
// of that union and the diameter D of objective (5).
#pragma once

#include <span>
#include <vector>

#include "oba/geometry/convex_part.h"
#include "oba/geometry/mass_properties.h"
#include "oba/util/result.h"

namespace oba {

class Shape {
 public:
  // Builds a shape from parts given in the user's frame. The body frame is
  // moved to the centre of mass of the union: `center_of_mass()` says where
  // that is in the user's frame, and the parts are stored relative to it.
  // Overlapping polyhedral parts (a jack's three boxes) are counted once, by
  // inclusion–exclusion over their exact intersections. Fails for no parts,
  // or a sphere that overlaps another part (its union has no closed form).
  static Result<Shape> build(std::vector<ConvexPart> parts);

  const std::vector<ConvexPart>& parts() const { return parts_; }

  // Per unit density: scale by the material density for the body's mass.
  const VolumeMoments& unit_moments() const { return moments_; }
  MassProperties mass_properties(double density) const;

  double volume() const { return moments_.volume; }
  Vec3 center_of_mass() const { return center_; }
  // The largest distance between two points of the shape (section 3.1.2:
  // "the largest distance between two vertices on the body").
  double diameter() const { return diameter_; }
  // The largest distance from the centre of mass to a point of the shape.
  double radius() const { return radius_; }
  // A single sphere about the centre of mass: turning the body moves none of
  // its surface, so no contact or overlap depends on its orientation.
  bool is_round() const { return parts_.size() == 1 && parts_[0].is_sphere() && parts_[0].center == Vec3::Zero(); }

 private:
  std::vector<ConvexPart> parts_;
  VolumeMoments moments_;  // about the centre of mass, unit density
  Vec3 center_ = Vec3::Zero();
  double diameter_ = 0.0;
  double radius_ = 0.0;
};

}  // namespace oba
