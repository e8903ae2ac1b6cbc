// The bodies that take part in a response QP (sections 3.2.1, 3.2.2): the
// dynamic bodies touched by a contact or a joint, each with six variables.
// Bodies that nothing touches keep their motion and stay out of the QP, so
// its size follows the contacts, not the scene.
#pragma once

#include <span>
#include <vector>

#include "oba/sim/friction_cone.h"
#include "oba/world/world.h"

namespace oba {

// Contacts receding slower than this (m/s) are at rest: the momentum QP
// leaves resting contacts at v⁺ = 0 to its tolerance, orders of magnitude
// below. The acceleration update gives such contacts their forces, and the
// momentum update ignores changes of kinetic energy below that of its bodies
// moving this fast.
inline constexpr double kStaticVelocity = 1e-6;

// The velocity of a contact point on B relative to A, v(q) of equation (17)
// before its projection on n (a side of -1 is the world, at rest).
Vec3 relative_contact_velocity(const World& world, const collision::Contact& c);

// The smaller diameter of a contact's two bodies (the world has none): the
// length the stages' tolerances are relative to.
double smaller_diameter(const World& world, const collision::Contact& c);

class ResponseBodies {
 public:
  // Numbers the dynamic bodies of `contacts` and of `joints`, in body order,
  // six variables apiece starting at variable 0.
  void collect(const World& world, std::span<const collision::Contact> contacts, std::span<const Joint> joints);

  // First variable (linear part; the angular part follows at +3) of body b,
  // or -1 when b has no variables (static, animated or untouched).
  int variable(int body) const { return body < 0 ? -1 : var_[static_cast<size_t>(body)]; }
  const std::vector<int>& bodies() const { return bodies_; }
  int num_variables() const { return 6 * static_cast<int>(bodies_.size()); }

 private:
  std::vector<int> var_;
  std::vector<int> bodies_;
};

}  // namespace oba
