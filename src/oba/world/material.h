// A material: what a contact needs (section 3.2) and what a body's mass is made of.
#pragma once

#include <string>

namespace oba {

struct Material {
  std::string name{};        // a label (a scene file refers to materials by it)
  double friction = 0.3;     // Coulomb coefficient μ of equation (14), >= 0
  double restitution = 0.3;  // coefficient ε of the bounce rule (20), in [0, 1]
  double density = 800.0;    // kg/m³, > 0 (the paper's wood, section 4)
};

// Two materials in contact combine by the geometric mean for friction (a
// frictionless surface stays frictionless against anything) and by the larger
// restitution (a bouncy ball bounces on a dead floor), as Box2D and Jolt do.
double combined_friction(const Material& a, const Material& b);
double combined_restitution(const Material& a, const Material& b);

}  // namespace oba
