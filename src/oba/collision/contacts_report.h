// The debugging aid behind `oba contacts SCENE --frame K`: for a world as it
// stands, every close pair with its separating plane, critical vertices and
// contact points, as JSON (schema in docs/collision.md), so that a user can
// see why two bodies do what they do.
#pragma once

#include <nlohmann/json.hpp>

#include "oba/world/world.h"

namespace oba::collision {

// The close pairs of `world` at its bodies' poses, with the scene's
// close_distance, slab_width and contact_tolerance.
nlohmann::json contacts_report(const World& world);

}  // namespace oba::collision
