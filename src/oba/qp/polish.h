// Solution polishing: from an interior-point solution, guess the active
// constraints and solve the equality-constrained QP they define exactly.
//
// An interior-point method stops at a small duality gap, not at the
// optimum: a constraint that is active with a tiny multiplier is left slack
// by about gap / multiplier, and an inactive one may hold a variable a hair
// away from where the objective wants it. The simulation's stages need the
// point itself (a body at rest must stay exactly at rest), so, as OSQP does,
// the rows whose dual exceeds their slack are taken as active, the KKT
// system [P + δI, Cᵀ; C, −(E + δI)] is factored (qp/kkt_system.h, δ = 1e-10;
// C holds every constraint, E = 0 on the active ones and 1e20 on the others,
// so that the pattern, and the symbolic analysis kept for it, is the
// problem's) and refined against the unregularised system, and the polished
// point replaces the solution only if it satisfies every constraint and
// every dual sign to the given tolerance with residuals no worse than before.
#pragma once

#include "oba/qp/problem.h"
#include "oba/qp/solver.h"

namespace oba::qp {

// Polishes an Optimal `result` of `problem` in place; returns whether the
// polished point was accepted. Results of any other status are left alone.
// Each thread keeps its polish's storage and analyses from call to call.
bool polish(const Problem& problem, Result& result, double tolerance = 1e-9);

// Polishes from a guess (x, y, z) instead of a solve, for a QP solved again
// after a small change (the position update's next iteration): the active
// set is read off the guess as above, then mended for a few rounds, as an
// active-set method would: rows whose dual has the wrong sign are dropped
// (dependent rows, a face's vertices on a flat part, get their force
// spread the least-squares way, which can pull on some of them), rows the
// point violates are added. δ is 1e-7 here: at 1e-10 such dependent rows,
// on plane variables of zero curvature, cancel to an exact zero pivot. The
// point replaces an interior-point solve if it satisfies every constraint
// and every dual sign to `tolerance`, when it is the QP's exact optimum.
// Returns whether it did; `result` then holds that point (status Optimal,
// no iterations), and is left alone otherwise.
// The guess may be the head of a longer buffer (qp::grown_head).
bool polish_guess(const Problem& problem, Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<const Eigen::VectorXd> y,
                  Eigen::Ref<const Eigen::VectorXd> z, Result& result, double tolerance = 1e-9);

}  // namespace oba::qp
