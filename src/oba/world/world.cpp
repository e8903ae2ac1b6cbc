#include "oba/world/world.h"

namespace oba {

void World::assign_mass(Body& body) const {
  if (!body.is_dynamic()) {
    body.mass = 0.0;
    body.inv_mass = 0.0;
    body.inertia = Mat3::Zero();
    body.inv_inertia = Mat3::Zero();
    return;
  }
  const MassProperties m = shape_of(body).mass_properties(material_of(body).density);
  body.mass = m.mass;
  body.inv_mass = 1.0 / m.mass;
  body.inertia = m.inertia;
  body.inv_inertia = m.inertia.inverse();
}

double World::kinetic_energy() const {
  double e = 0.0;
  for (const Body& b : bodies) e += b.kinetic_energy();
  return e;
}

double World::potential_energy() const {
  double e = 0.0;
  for (const Body& b : bodies) {
    if (b.is_dynamic()) e -= b.mass * settings.gravity.dot(b.x);
  }
  return e;
}

}  // namespace oba
