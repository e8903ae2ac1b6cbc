#include "oba/qp/clp_solver.h"

#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <CoinFinite.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace oba::qp {

namespace {

// Clp spells "no bound" as ±COIN_DBL_MAX.
double to_clp(double bound) {
  if (bound == kInfinity) return COIN_DBL_MAX;
  if (bound == -kInfinity) return -COIN_DBL_MAX;
  return bound;
}

std::vector<double> to_clp(const Vector& v) {
  std::vector<double> out(static_cast<std::size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) out[static_cast<std::size_t>(i)] = to_clp(v[i]);
  return out;
}

Status status_from_clp(const ClpSimplex& model) {
  switch (model.status()) {
    case 0: return Status::Optimal;
    case 1: return Status::PrimalInfeasible;
    case 2: return Status::DualInfeasible;
    case 3: return Status::IterationLimit;
    default: return Status::NumericalFailure;
  }
}

// The largest finite bound: the scale of the data, as opposed to that of the
// iterate, which Clp sometimes ends with huge free variables of no curvature.
double data_scale(const Problem& p) {
  double scale = 1.0;
  for (const Vector* v : {&p.l, &p.u, &p.xl, &p.xu})
    for (Eigen::Index i = 0; i < v->size(); ++i)
      if (std::isfinite((*v)[i])) scale = std::max(scale, std::abs((*v)[i]));
  return scale;
}

constexpr double kClpTimeLimit = 60.0;

bool accepted(const Residuals& r, double scale) {
  return r.primal_relative <= ClpSolver::kClpAcceptance && r.primal <= ClpSolver::kClpAcceptance * scale &&
         r.dual_relative <= ClpSolver::kClpAcceptance && r.gap_relative <= ClpSolver::kClpAcceptance;
}

double worst(const Residuals& r) { return std::max({r.primal_relative, r.dual_relative, r.gap_relative}); }

}  // namespace

Result ClpSolver::solve_with(const Problem& problem, Algorithm algorithm) const {
  const int n = problem.num_variables();
  const int m = problem.num_constraints();
  const SparseMatrix& a = problem.A;
  // Clp reads the lower triangle column by column: the transpose of our upper one.
  const EigenSparse lower = problem.P.transpose();

  ClpSimplex model;
  model.setLogLevel(settings.verbose ? 1 : 0);
  // Clp's QP simplex can cycle for ever (seen on degenerate position
  // updates), so it always gets an iteration and a time limit.
  model.setMaximumIterations(std::max(1000, 20 * (n + m)));
  model.setMaximumSeconds(std::min(settings.time_limit_seconds, kClpTimeLimit));
  const std::vector<double> xl = to_clp(problem.xl), xu = to_clp(problem.xu);
  const std::vector<double> l = to_clp(problem.l), u = to_clp(problem.u);
  model.loadProblem(n, m, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), xl.data(), xu.data(),
                    problem.q.data(), l.data(), u.data());
  if (lower.nonZeros() > 0)
    model.loadQuadraticObjective(n, lower.outerIndexPtr(), lower.innerIndexPtr(), lower.valuePtr());
  model.setObjectiveOffset(-problem.r);  // Clp's offset enters with a minus sign

  if (algorithm == Algorithm::PrimalSimplex) {
    model.primal();
  } else {
    model.setPrimalTolerance(1e-10);
    model.setDualTolerance(1e-10);
    ClpSolve options;
    if (algorithm == Algorithm::UnscaledBarrier) model.scaling(0);
    if (algorithm == Algorithm::Barrier || algorithm == Algorithm::UnscaledBarrier) {
      options.setSolveType(ClpSolve::useBarrierNoCross);
      options.setPresolveType(ClpSolve::presolveOff);
    } else {
      // No crossover: Clp's crossover runs its QP simplex, which aborted the
      // process on an infeasible position update.
      options.setSolveType(ClpSolve::useBarrierNoCross);
      options.setPresolveType(ClpSolve::presolveOn);
    }
    model.initialSolve(options);
  }

  Result result;
  result.status = status_from_clp(model);
  result.x = Eigen::Map<const Eigen::VectorXd>(model.primalColumnSolution(), n);
  result.y = Eigen::Map<const Eigen::VectorXd>(model.dualRowSolution(), m);
  result.z = Eigen::Map<const Eigen::VectorXd>(model.dualColumnSolution(), n);
  result.iterations = model.numberIterations();
  result.objective = problem.objective(result.x);
  result.residuals = compute_residuals(problem, result.x, result.y, result.z);
  if (result.status == Status::Optimal && !accepted(result.residuals, data_scale(problem)))
    result.status = Status::NumericalFailure;
  return result;
}

void ClpSolver::solve(const Problem& problem, Result& out) {
  validate(problem);
  const auto start = std::chrono::steady_clock::now();
  std::vector<Algorithm> attempts{algorithm_};
  if (algorithm_ == Algorithm::Automatic)
    attempts = {Algorithm::Barrier, Algorithm::UnscaledBarrier, Algorithm::PresolvedBarrier};
  Result best;
  int iterations = 0;
  for (Algorithm algorithm : attempts) {
    Result r = solve_with(problem, algorithm);
    iterations += r.iterations;
    // An accepted optimum or a verdict of infeasibility ends the search; of
    // failed attempts the one with the smallest residuals is kept.
    const bool final = r.status != Status::NumericalFailure && r.status != Status::IterationLimit;
    if (final || best.x.size() == 0 || worst(r.residuals) < worst(best.residuals)) best = std::move(r);
    if (final) break;
  }
  best.iterations = iterations;
  best.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out = std::move(best);
}

}  // namespace oba::qp
