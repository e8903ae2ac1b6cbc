// Everything that a scene may set about how it is simulated.
#pragma once

#include "oba/geometry/types.h"

namespace oba {

// The objective of the position update (section 3.1.2).
enum class PositionObjective {
  kDiameterWeighted,  // equation (5): |ΔΔx|² + D² |ΔΔr|²
  kMassWeighted,      // equation (6): m |ΔΔx|² + ΔΔrᵀ I ΔΔr
};

struct SolverSettings {
  PositionObjective objective = PositionObjective::kDiameterWeighted;
  // Two convex parts closer than this (m) form a close pair (section 3.1.1).
  double close_distance = 0.02;
  // Half-width (m) of the slab around a separating plane inside which a
  // vertex is critical (section 3.1.5).
  double slab_width = 0.02;
  // Per-iteration bound on each coordinate of Δr (section 3.1.6), radians.
  double rotation_bound = 0.1;
  // Overlap allowed after the position update, relative to the smaller diameter.
  double overlap_tolerance = 1e-6;
  // Contact features lie "on" the separating plane within this distance (m).
  double contact_tolerance = 1e-3;
  // The position loop stops when the objective improves by less than this
  // fraction; it gives up after `max_position_iterations` QPs.
  double improvement_tolerance = 1e-6;
  int max_position_iterations = 50;
  // Cone iterations of the acceleration update (section 3.2.2).
  int acceleration_iterations = 3;
  // The hybrid with retroactive detection (section 3.5): c_max = 0 is pure OBA.
  int hybrid_max_collisions = 0;
  double hybrid_min_velocity = 0.0;
};

struct SimulationSettings {
  Vec3 gravity = Vec3(0.0, 0.0, -10.0);  // z is up; the paper's |g| = 10
  double frame_time = 1.0 / 30.0;
  int frames = 300;
  SolverSettings solver;
};

}  // namespace oba
