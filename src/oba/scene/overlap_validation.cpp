#include "oba/scene/overlap_validation.h"

#include <algorithm>
#include <sstream>

namespace oba::scene {

std::vector<collision::Overlap> start_overlaps(const World& world) {
  return collision::find_overlaps(world, 0.0, world.settings.solver.overlap_tolerance);
}

void validate_world_overlaps(const World& world, std::span<const std::string> body_pointers, Diagnostics& d) {
  for (const collision::Overlap& o : start_overlaps(world)) {
    const Body& a = world.bodies[static_cast<size_t>(o.body_a)];
    const Body& b = world.bodies[static_cast<size_t>(o.body_b)];
    const double allowed = world.settings.solver.overlap_tolerance *
                           std::min(world.shape_of(a).diameter(), world.shape_of(b).diameter());
    std::ostringstream why;
    why.precision(3);
    why << "body '" << a.name << "' overlaps body '" << b.name << "' (" << body_pointers[static_cast<size_t>(o.body_b)]
        << ") by " << o.depth << " m at the start (parts " << o.part_a << " and " << o.part_b << "; at most "
        << allowed << " m is allowed: solver.overlap_tolerance times the smaller diameter)";
    d.error(body_pointers[static_cast<size_t>(o.body_a)], why.str());
  }
}

}  // namespace oba::scene
