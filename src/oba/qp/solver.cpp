#include "oba/qp/solver.h"

#include "oba/qp/clp_solver.h"
#include "oba/qp/interior_point_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace oba::qp {

std::string_view to_string(Status status) {
  switch (status) {
    case Status::Optimal: return "optimal";
    case Status::PrimalInfeasible: return "primal_infeasible";
    case Status::DualInfeasible: return "dual_infeasible";
    case Status::IterationLimit: return "iteration_limit";
    case Status::NumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

namespace {

// Adds one bound pair's share to the totals: the constraint violation of the
// value, the dual objective's term l·y⁺ − u·y⁻, and the dual infeasibility of
// a multiplier whose sign asks for a bound that does not exist (y > 0 with
// l = −∞, or y < 0 with u = +∞).
struct SideTotals {
  double violation = 0.0;
  double sign_violation = 0.0;
  double support = 0.0;
  double bound_norm = 0.0;
};

void add_side(double value, double lo, double hi, double dual, SideTotals& t) {
  t.violation = std::max({t.violation, lo - value, value - hi});
  if (dual > 0.0) {
    if (std::isfinite(lo)) t.support += lo * dual;
    else t.sign_violation = std::max(t.sign_violation, dual);
  }
  if (dual < 0.0) {
    if (std::isfinite(hi)) t.support += hi * dual;
    else t.sign_violation = std::max(t.sign_violation, -dual);
  }
  if (std::isfinite(lo)) t.bound_norm = std::max(t.bound_norm, std::abs(lo));
  if (std::isfinite(hi)) t.bound_norm = std::max(t.bound_norm, std::abs(hi));
}

}  // namespace

Residuals compute_residuals(const Problem& p, Eigen::Ref<const Eigen::VectorXd> x,
                            Eigen::Ref<const Eigen::VectorXd> y, Eigen::Ref<const Eigen::VectorXd> z) {
  ResidualScratch scratch;
  return compute_residuals(p, x, y, z, scratch);
}

Residuals compute_residuals(const Problem& p, Eigen::Ref<const Eigen::VectorXd> x,
                            Eigen::Ref<const Eigen::VectorXd> y, Eigen::Ref<const Eigen::VectorXd> z,
                            ResidualScratch& scratch) {
  auto px = grown_head(scratch.px, x.size());
  auto ax = grown_head(scratch.ax, p.A.rows());
  auto aty = grown_head(scratch.aty, p.A.cols());
  px.noalias() = p.P.selfadjointView<Eigen::Upper>() * x;
  ax.noalias() = p.A * x;
  aty.noalias() = p.A.transpose() * y;
  SideTotals t;
  for (Eigen::Index i = 0; i < ax.size(); ++i) add_side(ax[i], p.l[i], p.u[i], y[i], t);
  for (Eigen::Index j = 0; j < x.size(); ++j) add_side(x[j], p.xl[j], p.xu[j], z[j], t);

  Residuals r;
  auto inf_norm = [](const auto& v) { return v.size() ? v.template lpNorm<Eigen::Infinity>() : 0.0; };
  r.primal = t.violation;
  r.dual = std::max(inf_norm(px + p.q - aty - z), t.sign_violation);
  r.primal_relative = r.primal / std::max({1.0, inf_norm(ax), inf_norm(x), t.bound_norm});
  r.dual_relative = r.dual / std::max({1.0, inf_norm(px), inf_norm(p.q), inf_norm(aty), inf_norm(z)});
  const double xpx = x.dot(px);
  r.primal_objective = 0.5 * xpx + p.q.dot(x) + p.r;
  r.dual_objective = -0.5 * xpx + t.support + p.r;
  r.gap_relative = std::abs(r.primal_objective - r.dual_objective) /
                   std::max({1.0, std::abs(r.primal_objective), std::abs(r.dual_objective)});
  return r;
}

void Result::reset(Eigen::Index n, Eigen::Index m) {
  status = Status::NumericalFailure;
  x.setZero(n);
  y.setZero(m);
  z.setZero(n);
  objective = 0.0;
  residuals = {};
  iterations = 0;
  seconds = 0.0;
}

Backend parse_backend(std::string_view name) {
  if (name == "clp") return Backend::Clp;
  if (name == "oba") return Backend::Oba;
  throw std::invalid_argument("unknown QP backend '" + std::string(name) + "' (expected clp or oba)");
}

std::unique_ptr<Solver> make_solver(Backend backend, const Settings& settings) {
  std::unique_ptr<Solver> solver;
  if (backend == Backend::Clp) solver = std::make_unique<ClpSolver>();
  else solver = std::make_unique<InteriorPointSolver>();
  solver->settings = settings;
  return solver;
}

}  // namespace oba::qp
