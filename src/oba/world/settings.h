// Everything that a scene may set about how it is simulated (public API:
// Scene::set_settings checks each field against the range written beside it).
#pragma once

#include <string>

#include "oba/geometry/types.h"

namespace oba {

// The objective of the position update (section 3.1.2).
enum class PositionObjective {
  kDiameterWeighted,  // equation (5): |ΔΔx|² + D² |ΔΔr|²
  kMassWeighted,      // equation (6): m |ΔΔx|² + ΔΔrᵀ I ΔΔr
};

// When an island of bodies goes to sleep (docs/frame-loop.md: islands and
// sleeping): all its bodies below both speeds for `frames` frames in a row.
// Asleep, it is not simulated: poses frozen, velocities zero, until an
// awake, animated or blasted body comes within reach or a joint partner moves.
struct SleepSettings {
  bool enabled = true;
  double linear_speed = 0.01;   // m/s
  double angular_speed = 0.05;  // rad/s
  int frames = 30;              // 1 to 1e6; one second at the default frame time
};

struct SolverSettings {
  PositionObjective objective = PositionObjective::kDiameterWeighted;
  // Two convex parts closer than this (m) form a close pair (section 3.1.1).
  double close_distance = 0.02;  // m, > 0
  // Half-width (m) of the slab around a separating plane inside which a
  // vertex is critical (section 3.1.5).
  double slab_width = 0.02;  // m, > 0
  // Whether close pairs and critical slabs reach as far as the bodies still
  // have to go to their targets (docs/position-update.md). Off, a pair is
  // close only by its gap at the current positions, as in the paper's
  // Table 1, and a body fast enough to pass a thin wall within one frame
  // does (section 3.5).
  bool look_ahead = true;
  // Whether a position QP after the first of a frame is solved from the
  // last QP's active set (qp::polish_guess), with the interior-point solver
  // only where that fails (docs/position-update.md). Off, every QP goes to
  // the solver; the positions agree to the QP tolerances.
  bool active_set_guess = true;
  // Whether the first QP of each stage in a frame is first tried from the
  // last frame's active set and multipliers, carried by pair and contact
  // identity (qp::polish_guess, sim/contact_warm_start.h,
  // docs/position-update.md). Off, every frame starts cold; the results
  // agree to the QP tolerances.
  bool warm_start_frames = true;
  // Per-iteration bound on each coordinate of Δr (section 3.1.6), radians.
  double rotation_bound = 0.1;  // rad, in (0, π]
  // Overlap allowed after the position update, relative to the smaller diameter.
  double overlap_tolerance = 1e-6;  // >= 0, a fraction
  // Contact features lie "on" the separating plane within this distance (m):
  // a body resting on two feet must see both, or the acceleration update
  // tips it onto the one it misses and it see-saws from frame to frame
  // (docs/contact-response.md, "Decision: a 5 mm contact tolerance").
  double contact_tolerance = 5e-3;  // m, > 0
  // The position loop stops when the objective improves by less than this
  // fraction; it gives up after `max_position_iterations` QPs.
  double improvement_tolerance = 1e-6;  // > 0, a fraction
  int max_position_iterations = 50;  // 1 to 1e6
  // Contacts approaching slower than this (m/s) do not bounce (ε = 0): the
  // velocity that gravity adds in one frame, g Δt = 0.33 m/s at the paper's
  // constants, must not make a resting body hop (Box2D and Jolt use the same
  // rule, with 1 m/s).
  double restitution_threshold = 1.0;  // m/s, >= 0
  // Most solves of the acceleration update's cone iteration (section 3.2.2).
  // The paper stops at 3; oba allows 20, so that a sliding contact is not
  // left on the side of its cone, and stops earlier when no side case is
  // left or no tip moves by what a frame can show (docs/contact-response.md).
  int acceleration_iterations = 20;  // 1 to 1000
  // The hybrid with retroactive detection (section 3.5): a pair of bodies is
  // resolved by retroactive detection for its first c_max collisions within
  // a frame, and only while it collides faster than v_min (m/s); OBA does
  // the rest. c_max = 0 is pure OBA; c_max = 1000000 (the most the scene file
  // takes) is pure RD in practice.
  int hybrid_max_collisions = 0;  // 0 to 1e6
  double hybrid_min_velocity = 0.0;  // m/s, >= 0
  // The QP backend of every stage: "oba" (the interior-point solver) or "clp".
  std::string qp_backend = "oba";
  SleepSettings sleep;
  // Threads that solve the islands of a frame at once; 0: all cores. The
  // results do not depend on it.
  int threads = 0;  // 0 to 1024
};

struct SimulationSettings {
  Vec3 gravity = Vec3(0.0, 0.0, -10.0);  // m/s², finite; z is up; the paper's |g| = 10
  double frame_time = 1.0 / 30.0;  // s, > 0 (the paper's Δt)
  int frames = 300;  // >= 0: what `oba run` simulates unless told otherwise
  SolverSettings solver;
};

}  // namespace oba
