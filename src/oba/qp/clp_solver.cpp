#include "oba/qp/clp_solver.h"

#include <ClpSimplex.hpp>
#include <CoinFinite.hpp>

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

std::vector<double> to_clp(const Eigen::VectorXd& v) {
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

}  // namespace

Result ClpSolver::solve(const Problem& problem) {
  validate(problem);
  const auto start = std::chrono::steady_clock::now();
  const int n = problem.num_variables();
  const int m = problem.num_constraints();

  SparseMatrix a = problem.A;
  a.makeCompressed();
  // Clp reads the lower triangle column by column: the transpose of our upper one.
  SparseMatrix lower = problem.P.transpose();
  lower.makeCompressed();

  ClpSimplex model;
  model.setLogLevel(settings.verbose ? 1 : 0);
  model.setMaximumIterations(settings.max_iterations > 0 ? 1000000 : 0);
  if (settings.time_limit_seconds < 1e29) model.setMaximumSeconds(settings.time_limit_seconds);
  const std::vector<double> xl = to_clp(problem.xl), xu = to_clp(problem.xu);
  const std::vector<double> l = to_clp(problem.l), u = to_clp(problem.u);
  model.loadProblem(n, m, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), xl.data(), xu.data(),
                    problem.q.data(), l.data(), u.data());
  if (lower.nonZeros() > 0)
    model.loadQuadraticObjective(n, lower.outerIndexPtr(), lower.innerIndexPtr(), lower.valuePtr());
  model.setObjectiveOffset(-problem.r);  // Clp's offset enters with a minus sign

  if (algorithm_ == Algorithm::Barrier) model.barrier(false);
  else model.primal();

  Result result;
  result.status = status_from_clp(model);
  result.x = Eigen::Map<const Eigen::VectorXd>(model.primalColumnSolution(), n);
  result.y = Eigen::Map<const Eigen::VectorXd>(model.dualRowSolution(), m);
  result.z = Eigen::Map<const Eigen::VectorXd>(model.dualColumnSolution(), n);
  result.iterations = model.numberIterations();
  result.objective = problem.objective(result.x);
  result.residuals = compute_residuals(problem, result.x, result.y, result.z);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace oba::qp
