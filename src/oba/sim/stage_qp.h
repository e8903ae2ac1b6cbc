// How the three stages solve their QPs: tight tolerances, then polishing.
#pragma once

#include "oba/qp/polish.h"
#include "oba/qp/solver.h"

namespace oba {

// The stages need the solution itself, not only its objective, to the
// precision of the geometry: an interior-point solution that stops at a
// duality gap ε leaves an active row slack by about ε / (its multiplier),
// and resting contacts have tiny multipliers in the position QP. A body at
// rest then creeps by that slack every frame. Hence tolerances far tighter
// than the QP layer's defaults; the gap's, 1e-13, is about where the
// interior-point iterates stop improving on these problems (at 1e-14 some
// resting stacks end at the iteration limit).
inline qp::Settings stage_qp_settings() {
  qp::Settings s;
  s.eps_primal = 1e-12;
  s.eps_dual = 1e-12;
  s.eps_gap = 1e-13;
  return s;
}

// Solves and polishes (qp/polish.h): the active rows solved exactly, so that
// resting contacts hold bodies exactly where they are.
inline qp::Result solve_polished(qp::Solver& solver, const qp::Problem& problem) {
  qp::Result result = solver.solve(problem);
  qp::polish(problem, result);
  return result;
}

}  // namespace oba
