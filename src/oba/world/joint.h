// A joint (section 3.3): a point common to two bodies, or to a body and the
// world, that must stay common. Linked bodies are not a close pair.
#pragma once

#include "oba/geometry/types.h"

namespace oba {

struct Joint {
  int body_a = -1;
  int body_b = -1;  // -1: the world
  Vec3 anchor_a = Vec3::Zero();  // the common point in body A's coordinates
  Vec3 anchor_b = Vec3::Zero();  // in body B's coordinates, or in world coordinates
};

}  // namespace oba
