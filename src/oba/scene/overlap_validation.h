// The last check of a scene: no two bodies may overlap at the start. A
// position update that starts from overlapping bodies has no feasible
// separating plane to keep (section 3.1.1), so this is a scene error, not
// something for the simulation to repair.
#pragma once

#include <span>
#include <string>

#include "oba/scene/diagnostics.h"
#include "oba/world/world.h"

namespace oba::scene {

// Reports every pair of bodies that may collide (collision::find_overlaps:
// not both static or animated, not jointed) and overlap by more than the
// scene's contact tolerance: bodies written resting on each other with
// rounded coordinates are in contact, not overlapping. The report is at the
// pointer of the first body's entry, `body_pointers[i]` being body i's.
void validate_world_overlaps(const World& world, std::span<const std::string> body_pointers, Diagnostics& d);

}  // namespace oba::scene
