#include "oba/sim/response_bodies.h"

#include <algorithm>
#include <limits>

namespace oba {

Vec3 relative_contact_velocity(const World& world, const collision::Contact& c) {
  Vec3 rel = Vec3::Zero();
  if (c.body_b >= 0) rel += world.bodies[static_cast<size_t>(c.body_b)].point_velocity(c.point);
  if (c.body_a >= 0) rel -= world.bodies[static_cast<size_t>(c.body_a)].point_velocity(c.point);
  return rel;
}

double smaller_diameter(const World& world, const collision::Contact& c) {
  double diameter = std::numeric_limits<double>::infinity();
  for (int body : {c.body_a, c.body_b}) {
    if (body >= 0) diameter = std::min(diameter, world.shape_of(world.bodies[static_cast<size_t>(body)]).diameter());
  }
  return diameter;
}

void ResponseBodies::collect(const World& world, std::span<const collision::Contact> contacts,
                             std::span<const Joint> joints) {
  var_.assign(world.bodies.size(), -1);
  auto mark = [&](int b) {
    if (b >= 0 && world.bodies[static_cast<size_t>(b)].is_dynamic()) var_[static_cast<size_t>(b)] = 0;
  };
  for (const collision::Contact& c : contacts) {
    mark(c.body_a);
    mark(c.body_b);
  }
  for (const Joint& j : joints) {
    mark(j.body_a);
    mark(j.body_b);
  }
  bodies_.clear();
  for (size_t b = 0; b < var_.size(); ++b) {
    if (var_[b] < 0) continue;
    var_[b] = 6 * static_cast<int>(bodies_.size());
    bodies_.push_back(static_cast<int>(b));
  }
}

}  // namespace oba
