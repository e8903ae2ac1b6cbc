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

Vec3 World::joint_gap(const Joint& j) const {
  const Body& a = bodies[static_cast<size_t>(j.body_a)];
  const Vec3 on_a = a.x + a.q * j.anchor_a;
  if (j.body_b < 0) return on_a - j.anchor_b;
  const Body& b = bodies[static_cast<size_t>(j.body_b)];
  return on_a - (b.x + b.q * j.anchor_b);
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
