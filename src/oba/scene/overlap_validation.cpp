#include "oba/scene/overlap_validation.h"

#include <sstream>

#include "oba/collision/close_pairs.h"

namespace oba::scene {

void validate_world_overlaps(const World& world, std::span<const std::string> body_pointers, Diagnostics& d) {
  const double tolerance = world.settings.solver.contact_tolerance;
  for (const collision::Overlap& o : collision::find_overlaps(world, tolerance)) {
    const Body& a = world.bodies[static_cast<size_t>(o.body_a)];
    const Body& b = world.bodies[static_cast<size_t>(o.body_b)];
    std::ostringstream why;
    why.precision(3);
    why << "body '" << a.name << "' overlaps body '" << b.name << "' (" << body_pointers[static_cast<size_t>(o.body_b)]
        << ") by " << o.depth << " m at the start (parts " << o.part_a << " and " << o.part_b << ")";
    d.error(body_pointers[static_cast<size_t>(o.body_a)], why.str());
  }
}

}  // namespace oba::scene
