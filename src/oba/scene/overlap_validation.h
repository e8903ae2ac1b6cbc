// The last check of a scene: no two bodies may overlap at the start. A
// position update that starts from overlapping bodies has no feasible
// separating plane to keep (section 3.1.1), so this is a scene error, not
// something for the simulation to repair.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "oba/collision/close_pairs.h"
#include "oba/scene/diagnostics.h"
#include "oba/world/world.h"

namespace oba::scene {

// The pairs of bodies that may collide (collision::find_overlaps: not both
// static or animated, not jointed) and overlap at the start by more than the
// position update lets any pair overlap at a frame's end: the overlap
// tolerance times the smaller diameter (SolverSettings::overlap_tolerance).
// A start that the simulation would have to push apart is refused rather
// than repaired in silence; bodies written resting on each other must touch
// to within that tolerance (docs/scene-format.md).
std::vector<collision::Overlap> start_overlaps(const World& world);

// Reports each of start_overlaps(world) at the pointer of the first body's
// entry, `body_pointers[i]` being body i's, naming both bodies and the depth.
void validate_world_overlaps(const World& world, std::span<const std::string> body_pointers, Diagnostics& d);

}  // namespace oba::scene
