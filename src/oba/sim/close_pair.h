// A close pair of the position update, the paper's P = ⟨A, B, C⟩ (section
// 3.1.5, Table 1): two convex parts of two bodies, their separating plane at
// the current positions, and the set C of their critical vertices, which
// only grows within a frame.
#pragma once

#include <vector>

#include "oba/collision/broad_phase.h"
#include "oba/collision/separating_plane.h"
#include "oba/geometry/types.h"

namespace oba {

struct ClosePair {
  collision::PartPair parts;
  collision::SeparatingPlane plane;
  Vec3 nx = Vec3::UnitX();  // the tangents of equation (7): n, nx, ny = n × nx
  Vec3 ny = Vec3::UnitY();
  std::vector<int> critical_a;  // vertex ids of part A (collision::kSphereSupport for a sphere)
  std::vector<int> critical_b;
  // The multiplier of the pair's non-overlap rows in the last QP solved: how
  // hard the targets press the two parts together, in objective units per
  // metre. It weights the pair's curvature term (PositionQp).
  double load = 0.0;
  // How far the pair's plane tilted in the loop's last step, |(δx, δy)| in
  // rad: with the bodies' last motions it sets the tilt margin of the pair's
  // rows in the next QP (PositionQp), once the pair has `overlapped`.
  double tilt = 0.0;
  // The pair overlapped beyond the tolerance at an iterate of this run of
  // the loop (one run per island and frame): from then on its rows keep the
  // tilt margin.
  bool overlapped = false;

  // Adds a critical vertex unless C has it already; returns whether it was new.
  static bool add_critical(std::vector<int>& set, int vertex) {
    for (int v : set) {
      if (v == vertex) return false;
    }
    set.push_back(vertex);
    return true;
  }
};

}  // namespace oba
