// Synthetic position-update QPs with the structure of paper section 3.1.4,
// for the QP tests and benchmarks until the simulation can dump real ones.
//
// Per body i (6 variables): Δx_i, Δr_i, objective (5)
//     |Δx_i − Δx_i^tgt|² + D_i² |Δr_i − Δr_i^tgt|²,   −0.1 ≤ (Δr_i)_k ≤ 0.1 (3.1.6).
// Per close pair (3 free variables with no curvature): δx, δy, d.
// Per critical vertex q of body A of a pair, constraint (11):
//     n·Δx_a − (n × (q − x_a))·Δr_a + (n_x·q) δx + (n_y·q) δy − d ≤ −n·q,
// and for a vertex of B, (12) with ≥.
// Bodies sit on a grid, touching; pairs are grid neighbours; critical vertices
// lie within a thin slab on their side of the plane; the targets push the bodies
// together, so that many constraints are active.
#pragma once

#include "oba/qp/problem.h"

#include <cstdint>

namespace oba::qp::testing {

struct SyntheticOptions {
  int bodies = 10;
  int pairs = 17;
  int vertices_per_side = 4;  ///< critical vertices of each body in each pair (4 for a cube face)
  double diameter = 1.0;      ///< D in objective (5)
  std::uint64_t seed = 1;
  /// Degeneracy: this many rows duplicated exactly, and this many added again
  /// with coefficients perturbed by 1e-9 relative (nearly parallel).
  int duplicated_rows = 0;
  int nearly_parallel_rows = 0;
  /// Adds this many contradicting rows (a copy of a row with its bound moved
  /// past the original's), making the problem primal infeasible.
  int contradictions = 0;
  /// Scales the targets (a small change gives a "slightly changed" problem).
  double target_scale = 1.0;
  /// Offsets the targets by this much relative (for warm-start tests).
  double target_perturbation = 0.0;
};

/// The problem, and the index of the first plane variable (all before it are body variables).
struct SyntheticProblem {
  Problem problem;
  int body_variables = 0;
};

SyntheticProblem make_position_update_qp(const SyntheticOptions& options);

}  // namespace oba::qp::testing
