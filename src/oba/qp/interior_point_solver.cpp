#include "oba/qp/interior_point_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace oba::qp {

namespace {

// Fraction of the way to the boundary that a step may go.
constexpr double kStepFraction = 0.995;
// Starting regularisation of the KKT matrix (scaled units), and the factor it
// grows by when a factorisation loses quasi-definiteness.
constexpr double kRegularisation = 1e-10;
constexpr double kRegularisationGrowth = 100.0;
constexpr int kFactorisationAttempts = 4;
// An unboundedness ray is only trusted once the iterates have grown this far.
constexpr double kDivergedNorm = 1e6;
constexpr double kRayTolerance = 1e-6;
// The centring target is kept above this fraction of the largest residual.
constexpr double kCentringFloor = 1e-3;
// A finite E entry bigger than this means "row inactive"; it keeps K finite.
constexpr double kMaxInverseWeight = 1e20;

// The stall rule: accurate already, but no longer cutting the distance to
// the tolerances by a tenth (the gap of large problems can sit at rounding
// level, a few times eps_gap, for dozens of iterations) for
// settings.stall_iterations iterations in a row.
class StallWatch {
 public:
  bool stalled(const Residuals& res, const Settings& settings) {
    const double ratio = std::max({res.primal_relative / settings.eps_primal, res.dual_relative / settings.eps_dual,
                                   res.gap_relative / settings.eps_gap});
    const bool accurate = res.primal_relative <= settings.stall_accuracy &&
                          res.dual_relative <= settings.stall_accuracy && res.gap_relative <= settings.stall_accuracy;
    stalled_ = accurate && ratio > 0.9 * best_ratio_ ? stalled_ + 1 : 0;
    best_ratio_ = std::min(best_ratio_, ratio);
    return settings.stall_iterations > 0 && stalled_ >= settings.stall_iterations;
  }

 private:
  double best_ratio_ = std::numeric_limits<double>::infinity();
  int stalled_ = 0;
};

}  // namespace

void InteriorPointSolver::set_warm_start(Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<const Eigen::VectorXd> y,
                                         Eigen::Ref<const Eigen::VectorXd> z) {
  grown_head(warm_x_, x.size()) = x;
  grown_head(warm_y_, y.size()) = y;
  grown_head(warm_z_, z.size()) = z;
  has_warm_start_ = x.size() == z.size();
  warm_n_ = x.size();
  warm_m_ = y.size();
}

void InteriorPointSolver::compute_residuals_scaled() {
  const int n = form_.n;
  v_.head(n) = x_;
  v_.tail(form_.m).noalias() = form_.A * x_;
  r_d_.noalias() = form_.P.selfadjointView<Eigen::Upper>() * x_;
  r_d_ += form_.q - y_hat_.head(n);
  r_d_.noalias() -= form_.A.transpose() * y_hat_.tail(form_.m);
  for (int k = 0; k < total_; ++k) {
    r_lo_[k] = has_lo_[k] != 0.0 ? v_[k] - s_lo_[k] - form_.lo[k] : 0.0;
    r_hi_[k] = has_hi_[k] != 0.0 ? v_[k] + s_hi_[k] - form_.hi[k] : 0.0;
    r_eq_[k] = is_eq_[k] != 0.0 ? v_[k] - form_.lo[k] : 0.0;
  }
}

double InteriorPointSolver::complementarity() const {
  if (sides_ == 0) return 0.0;
  return (s_lo_.dot(z_lo_) + s_hi_.dot(z_hi_)) / sides_;
}

bool InteriorPointSolver::factorize() {
  const int n = form_.n;
  for (int k = 0; k < total_; ++k) {
    double weight = 0.0;
    if (has_lo_[k] != 0.0) weight += z_lo_[k] / s_lo_[k];
    if (has_hi_[k] != 0.0) weight += z_hi_[k] / s_hi_[k];
    if (k < n) dx_diag_[k] = weight;
    else e_diag_[k - n] = is_eq_[k] != 0.0 ? 0.0 : std::min(1.0 / weight, kMaxInverseWeight);
  }
  for (int attempt = 0; attempt < kFactorisationAttempts; ++attempt) {
    if (kkt_.factorize(dx_diag_, e_diag_, rho_, delta_)) return true;
    rho_ *= kRegularisationGrowth;
    delta_ *= kRegularisationGrowth;
  }
  return false;
}

void InteriorPointSolver::solve_direction(const VectorView& rc_lo, const VectorView& rc_hi, Direction& d) {
  const int n = form_.n;
  const int m = form_.m;
  // Eliminate the slacks and multipliers: Δŷ_k = ξ_k − D_k (CΔx)_k.
  for (int k = 0; k < total_; ++k) {
    double xi = 0.0;
    if (has_lo_[k] != 0.0) xi += (-z_lo_[k] * r_lo_[k] - rc_lo[k]) / s_lo_[k];
    if (has_hi_[k] != 0.0) xi += (rc_hi[k] - z_hi_[k] * r_hi_[k]) / s_hi_[k];
    xi_[k] = xi;
  }
  bx_ = xi_.head(n) - r_d_;
  for (int r = 0; r < m; ++r) by_[r] = is_eq_[n + r] != 0.0 ? -r_eq_[n + r] : xi_[n + r] * e_diag_[r];
  last_solve_error_ = kkt_.solve(bx_, by_, d.x, w_);

  // Change of v. On inequality rows it is taken from the second block row,
  // Δv = by + E·w, rather than as ĀΔx: then Δŷ = −w exactly, and the solve's
  // small residual is not multiplied by D = 1/E (up to 1e16 on active rows)
  // on its way into the dual residual.
  dv_.head(n) = d.x;
  dv_.tail(m).noalias() = form_.A * d.x;
  for (int r = 0; r < m; ++r)
    if (is_eq_[n + r] == 0.0) dv_[n + r] = by_[r] + e_diag_[r] * w_[r];
  for (int k = 0; k < total_; ++k) {
    d.y_eq[k] = (k >= n && is_eq_[k] != 0.0) ? -w_[k - n] : 0.0;
    if (has_lo_[k] != 0.0) {
      d.s_lo[k] = dv_[k] + r_lo_[k];
      d.z_lo[k] = (-rc_lo[k] - z_lo_[k] * d.s_lo[k]) / s_lo_[k];
    }
    if (has_hi_[k] != 0.0) {
      d.s_hi[k] = -r_hi_[k] - dv_[k];
      d.z_hi[k] = (-rc_hi[k] - z_hi_[k] * d.s_hi[k]) / s_hi_[k];
    }
  }
}

double InteriorPointSolver::max_step(const Direction& d) const {
  double alpha = 1.0;
  auto limit = [&alpha](double value, double change) {
    if (change < 0.0) alpha = std::min(alpha, -value / change);
  };
  for (int k = 0; k < total_; ++k) {
    if (has_lo_[k] != 0.0) {
      limit(s_lo_[k], d.s_lo[k]);
      limit(z_lo_[k], d.z_lo[k]);
    }
    if (has_hi_[k] != 0.0) {
      limit(s_hi_[k], d.s_hi[k]);
      limit(z_hi_[k], d.z_hi[k]);
    }
  }
  return alpha;
}

bool InteriorPointSolver::primal_infeasibility_certificate() {
  // Farkas: with ŷ split into z_lo, z_hi ≥ 0 (and free ŷ on equalities), every
  // feasible x gives 0 ≤ z_loᵀ(v − lo) + z_hiᵀ(hi − v) = ŷᵀCx − support, so
  // support > ‖Cᵀŷ‖∞·‖x‖₁ rules all x out. Relative to the support, the test
  // below can only be fooled by a feasible point of 1-norm ≥ 1/eps_infeasible.
  double support = 0.0;
  for (int k = 0; k < total_; ++k) {
    if (has_lo_[k] != 0.0) support += form_.lo[k] * z_lo_[k];
    if (has_hi_[k] != 0.0) support -= form_.hi[k] * z_hi_[k];
    if (is_eq_[k] != 0.0) support += form_.lo[k] * y_hat_[k];
  }
  if (!(support > 0.0)) return false;
  const int n = form_.n;
  product_n_.noalias() = form_.A.transpose() * y_hat_.tail(form_.m);
  product_n_ += y_hat_.head(n);
  return product_n_.lpNorm<Eigen::Infinity>() <= settings.eps_infeasible * support;
}

bool InteriorPointSolver::dual_infeasibility_certificate(const VectorView& dx) {
  // A ray d with P̄d = 0, q̄ᵀd < 0 and Cd inside the recession cone of the
  // bounds proves the objective unbounded below, given a feasible point.
  if (x_.size() == 0 || x_.lpNorm<Eigen::Infinity>() < kDivergedNorm) return false;
  const double scale = dx.lpNorm<Eigen::Infinity>();
  if (scale == 0.0) return false;
  const double qd = form_.q.dot(dx) / scale;
  if (qd >= 0.0) return false;
  const double tol = kRayTolerance * -qd;
  product_n_.noalias() = form_.P.selfadjointView<Eigen::Upper>() * dx;
  if (product_n_.lpNorm<Eigen::Infinity>() / scale > tol) return false;
  const int n = form_.n;
  VectorView& ad = product_m_;
  ad.noalias() = form_.A * dx;
  for (int k = 0; k < total_; ++k) {
    const double cd = (k < n ? dx[k] : ad[k - n]) / scale;
    if (is_eq_[k] != 0.0 && std::abs(cd) > tol) return false;
    if (has_lo_[k] != 0.0 && cd < -tol) return false;
    if (has_hi_[k] != 0.0 && cd > tol) return false;
  }
  return true;
}

void InteriorPointSolver::initialise() {
  // x from the regularised problem min ½xᵀPx + qᵀx + ½‖(Cx)_k − t_k‖² over the
  // inequality entries (t_k the point of [lo_k, hi_k] nearest 0) subject to the
  // equalities; then slacks from x, pushed to at least 1, and unit multipliers.
  const int n = form_.n;
  const int m = form_.m;
  auto target = [this](int k) { return std::clamp(0.0, form_.lo[k], form_.hi[k]); };
  for (int k = 0; k < total_; ++k) {
    const bool bounded = has_lo_[k] != 0.0 || has_hi_[k] != 0.0;
    if (k < n) dx_diag_[k] = bounded ? 1.0 : 0.0;
    else e_diag_[k - n] = is_eq_[k] != 0.0 ? 0.0 : 1.0;
  }
  x_.setZero();
  y_hat_.setZero();
  if (!kkt_.factorize(dx_diag_, e_diag_, rho_, delta_)) {
    rho_ *= kRegularisationGrowth;
    delta_ *= kRegularisationGrowth;
    kkt_.factorize(dx_diag_, e_diag_, rho_, delta_);
  }
  for (int j = 0; j < n; ++j) bx_[j] = -form_.q[j] + (dx_diag_[j] != 0.0 ? target(j) : 0.0);
  for (int r = 0; r < m; ++r) by_[r] = is_eq_[n + r] != 0.0 ? form_.lo[n + r] : target(n + r);
  kkt_.solve(bx_, by_, x_, w_);
  if (!x_.allFinite()) x_.setZero();
  for (int r = 0; r < m; ++r)
    if (is_eq_[n + r] != 0.0 && std::isfinite(w_[r])) y_hat_[n + r] = -w_[r];
  v_.head(n) = x_;
  v_.tail(m).noalias() = form_.A * x_;
  for (int k = 0; k < total_; ++k) {
    s_lo_[k] = has_lo_[k] != 0.0 ? std::max(v_[k] - form_.lo[k], 1.0) : 0.0;
    s_hi_[k] = has_hi_[k] != 0.0 ? std::max(form_.hi[k] - v_[k], 1.0) : 0.0;
    z_lo_[k] = has_lo_[k];
    z_hi_[k] = has_hi_[k];
    if (is_eq_[k] == 0.0) y_hat_[k] = z_lo_[k] - z_hi_[k];
  }
}

bool InteriorPointSolver::warm_initialise(const Problem& problem) {
  const int n = form_.n;
  if (warm_n_ != n || warm_m_ != problem.num_constraints()) return false;
  // Primal point from the warm start; multipliers from its duals, both kept a
  // margin θ away from zero so that the first steps are not blocked.
  constexpr double theta = 1e-2;
  x_ = warm_x_.head(n).cwiseQuotient(form_.d);
  v_.head(n) = x_;
  v_.tail(form_.m).noalias() = form_.A * x_;
  y_hat_.setZero();
  for (int k = 0; k < total_; ++k) {
    double dual = 0.0;  // scaled dual of entry k
    if (k < n) dual = warm_z_[k] * form_.c * form_.d[k];
    else {
      const int source = form_.row_source[static_cast<std::size_t>(k - n)];
      if (source >= 0) dual = warm_y_[source] * form_.c / form_.e[k - n];
    }
    s_lo_[k] = has_lo_[k] != 0.0 ? std::max(v_[k] - form_.lo[k], theta) : 0.0;
    s_hi_[k] = has_hi_[k] != 0.0 ? std::max(form_.hi[k] - v_[k], theta) : 0.0;
    z_lo_[k] = has_lo_[k] != 0.0 ? std::max(dual, theta) : 0.0;
    z_hi_[k] = has_hi_[k] != 0.0 ? std::max(-dual, theta) : 0.0;
    y_hat_[k] = is_eq_[k] != 0.0 ? dual : z_lo_[k] - z_hi_[k];
  }
  return true;
}

void InteriorPointSolver::solve(const Problem& problem, Result& result) {
  validate(problem);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  build_standard_form(problem, form_);
  const int n = form_.n;
  const int m = form_.m;
  total_ = n + m;
  result.reset(n, problem.num_constraints());
  if (form_.trivially_infeasible) {
    has_warm_start_ = false;
    result.status = Status::PrimalInfeasible;
    result.residuals = compute_residuals(problem, result.x, result.y, result.z, residual_scratch_);
    result.objective = result.residuals.primal_objective;
    result.seconds = elapsed();
    return;
  }

  start_iterate(problem);

  Status status = Status::IterationLimit;
  int iteration = 0;
  StallWatch stall;
  for (;; ++iteration) {
    compute_residuals_scaled();
    recover(form_, problem, x_, y_hat_, result.x, result.y, result.z);
    result.residuals = compute_residuals(problem, result.x, result.y, result.z, residual_scratch_);
    const Residuals& res = result.residuals;
    const double mu = complementarity();
    if (settings.verbose)
      std::fprintf(stderr, "%3d  obj %+.10e  pres %.2e  dres %.2e  gap %.2e  mu %.2e  scaled rd %.2e  kkt err %.1e\n", iteration,
                   res.primal_objective, res.primal_relative, res.dual_relative, res.gap_relative, mu, r_d_.lpNorm<Eigen::Infinity>(), last_solve_error_);
    if (converged(res)) {
      status = Status::Optimal;
      break;
    }
    if (primal_infeasibility_certificate()) {
      status = Status::PrimalInfeasible;
      break;
    }
    if (stall.stalled(res, settings)) break;
    if (iteration >= settings.max_iterations || elapsed() > settings.time_limit_seconds) break;
    if (!factorize()) {
      status = Status::NumericalFailure;
      break;
    }
    // Mehrotra's predictor-corrector: both directions from one factorisation.
    correct(centring_target(mu));
    if (!combined_.x.allFinite()) {
      status = Status::NumericalFailure;
      break;
    }
    if (dual_infeasibility_certificate(combined_.x)) {
      status = Status::DualInfeasible;
      break;
    }
    take_step();
  }

  result.status = status;
  result.iterations = iteration;
  // ½xᵀPx + qᵀx + r at result.x, which the last residuals were computed at.
  result.objective = result.residuals.primal_objective;
  result.seconds = elapsed();
}

void InteriorPointSolver::start_iterate(const Problem& problem) {
  const int n = form_.n;
  const int m = form_.m;
  carve(storage_, {{&has_lo_, total_}, {&has_hi_, total_}, {&is_eq_, total_},
                   {&x_, n}, {&y_hat_, total_}, {&s_lo_, total_}, {&z_lo_, total_}, {&s_hi_, total_}, {&z_hi_, total_},
                   {&v_, total_}, {&r_d_, n}, {&r_lo_, total_}, {&r_hi_, total_}, {&r_eq_, total_},
                   {&dx_diag_, n}, {&e_diag_, m}, {&xi_, total_}, {&bx_, n}, {&by_, m}, {&w_, m}, {&dv_, total_},
                   {&rc_lo_, total_}, {&rc_hi_, total_}, {&product_n_, n}, {&product_m_, m},
                   {&affine_.x, n}, {&affine_.y_eq, total_}, {&affine_.s_lo, total_}, {&affine_.z_lo, total_},
                   {&affine_.s_hi, total_}, {&affine_.z_hi, total_},
                   {&combined_.x, n}, {&combined_.y_eq, total_}, {&combined_.s_lo, total_}, {&combined_.z_lo, total_},
                   {&combined_.s_hi, total_}, {&combined_.z_hi, total_}});
  sides_ = 0;
  for (int k = 0; k < total_; ++k) {
    const bool eq = k >= n && form_.lo[k] == form_.hi[k];
    is_eq_[k] = eq ? 1.0 : 0.0;
    has_lo_[k] = !eq && std::isfinite(form_.lo[k]) ? 1.0 : 0.0;
    has_hi_[k] = !eq && std::isfinite(form_.hi[k]) ? 1.0 : 0.0;
    sides_ += static_cast<int>(has_lo_[k] + has_hi_[k]);
  }
  for (VectorView* vec : {&s_lo_, &z_lo_, &s_hi_, &z_hi_, &v_, &r_lo_, &r_hi_, &r_eq_, &xi_, &dv_, &rc_lo_, &rc_hi_})
    vec->setZero();
  for (Direction* d : {&affine_, &combined_}) {
    for (VectorView* vec : {&d->x, &d->y_eq, &d->s_lo, &d->z_lo, &d->s_hi, &d->z_hi}) vec->setZero();
  }
  for (VectorView* vec : {&r_d_, &dx_diag_, &bx_, &e_diag_, &by_, &w_}) vec->setZero();
  rho_ = kRegularisation;
  delta_ = kRegularisation;

  kkt_.setup(form_.P, form_.A, settings.linear_system);
  if (!(has_warm_start_ && warm_initialise(problem))) initialise();
  has_warm_start_ = false;
}

bool InteriorPointSolver::converged(const Residuals& res) const {
  return res.primal_relative <= settings.eps_primal && res.dual_relative <= settings.eps_dual &&
         res.gap_relative <= settings.eps_gap;
}

double InteriorPointSolver::centring_target(double mu) {
  // Predictor: the affine-scaling direction (no centring).
  rc_lo_ = s_lo_.cwiseProduct(z_lo_);
  rc_hi_ = s_hi_.cwiseProduct(z_hi_);
  solve_direction(rc_lo_, rc_hi_, affine_);
  double sigma = 0.0;
  if (sides_ > 0 && mu > 0.0) {
    const double alpha_aff = max_step(affine_);
    const double mu_aff = ((s_lo_ + alpha_aff * affine_.s_lo).dot(z_lo_ + alpha_aff * affine_.z_lo) +
                           (s_hi_ + alpha_aff * affine_.s_hi).dot(z_hi_ + alpha_aff * affine_.z_hi)) /
                          sides_;
    sigma = std::clamp(std::pow(mu_aff / mu, 3), 0.0, 1.0);
  }
  // Centring target. Mehrotra's σμ, but not far below the infeasibility:
  // once complementarity outruns the residuals, the diagonals z/s grow
  // without bound, the KKT solves lose the digits the residuals need, and
  // the method stalls with μ → 0 and r_d fixed (seen on QBEACONF).
  const double infeasibility = std::max({r_d_.lpNorm<Eigen::Infinity>(), r_lo_.lpNorm<Eigen::Infinity>(),
                                         r_hi_.lpNorm<Eigen::Infinity>(), r_eq_.lpNorm<Eigen::Infinity>()});
  return std::max(sigma * mu, std::min(mu, kCentringFloor * infeasibility));
}

void InteriorPointSolver::correct(double target) {
  // Corrector: centring plus Mehrotra's second-order term, same factorisation.
  for (int k = 0; k < total_; ++k) {
    rc_lo_[k] = has_lo_[k] * (s_lo_[k] * z_lo_[k] + affine_.s_lo[k] * affine_.z_lo[k] - target);
    rc_hi_[k] = has_hi_[k] * (s_hi_[k] * z_hi_[k] + affine_.s_hi[k] * affine_.z_hi[k] - target);
  }
  solve_direction(rc_lo_, rc_hi_, combined_);
}

void InteriorPointSolver::take_step() {
  const double alpha = sides_ > 0 ? std::min(1.0, kStepFraction * max_step(combined_)) : 1.0;
  x_ += alpha * combined_.x;
  s_lo_ += alpha * combined_.s_lo;
  z_lo_ += alpha * combined_.z_lo;
  s_hi_ += alpha * combined_.s_hi;
  z_hi_ += alpha * combined_.z_hi;
  for (int k = 0; k < total_; ++k)
    y_hat_[k] = is_eq_[k] != 0.0 ? y_hat_[k] + alpha * combined_.y_eq[k] : z_lo_[k] - z_hi_[k];
}

}  // namespace oba::qp
