// The world: what a scene file describes and what the simulation advances.
#pragma once

#include <string>
#include <vector>

#include "oba/geometry/shape.h"
#include "oba/world/animated_path.h"
#include "oba/world/body.h"
#include "oba/world/joint.h"
#include "oba/world/material.h"
#include "oba/world/scripted_event.h"
#include "oba/world/settings.h"

namespace oba {

struct World {
  std::string name;
  SimulationSettings settings;
  std::vector<Material> materials;
  std::vector<Shape> shapes;  // shared by bodies of the same shape
  std::vector<Body> bodies;
  std::vector<AnimatedPath> paths;
  std::vector<Joint> joints;
  std::vector<BlastEvent> events;

  int frame = 0;      // frames completed
  double time = 0.0;  // simulated seconds

  const Shape& shape_of(const Body& b) const { return shapes[static_cast<size_t>(b.shape)]; }
  const Material& material_of(const Body& b) const { return materials[static_cast<size_t>(b.material)]; }

  // Sets a body's mass properties from its shape and material density
  // (zero inverses for static and animated bodies: infinite mass).
  void assign_mass(Body& body) const;

  // How far a joint's common point has come apart: A's point minus B's (or
  // minus the world point), zero when the joint holds exactly.
  Vec3 joint_gap(const Joint& j) const;

  double kinetic_energy() const;
  // Potential energy -m g·x summed over the dynamic bodies.
  double potential_energy() const;
};

}  // namespace oba
