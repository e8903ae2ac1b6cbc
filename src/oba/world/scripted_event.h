// Scripted events: things that happen to the scene at a given frame, such as
// the blast waves that knock down the paper's wall (section 4).
#pragma once

#include "oba/geometry/types.h"

namespace oba {

// At the start of `frame`, every dynamic body whose centre of mass lies
// within `radius` of `center` receives the impulse `impulse` (N·s) pointing
// away from the centre, scaled linearly from full at the centre to zero at
// the radius, through its centre of mass.
struct BlastEvent {
  int frame = 0;               // >= 0: 0 is before the first frame
  Vec3 center = Vec3::Zero();  // m, within ±1e6
  double radius = 1.0;         // m, > 0
  double impulse = 0.0;        // N·s at the centre, >= 0
};

}  // namespace oba
