// oba's own QP solver: a primal-dual interior-point method with Mehrotra's
// predictor-corrector, designed for the simulation's problems (paper 3.1.4,
// 3.2.1, 3.2.2): P positive semidefinite and block-diagonal per body, free
// plane variables with no curvature, thousands of inequalities, re-solved
// often with the same sparsity.
//
// Method (design notes in docs/qp.md):
// * the problem is brought to StandardForm (singleton rows become bounds,
//   Ruiz scaling) and every finite side of every bound gets a slack s ≥ 0 and
//   a multiplier z ≥ 0; equality rows keep a free multiplier;
// * each iteration eliminates s and z and solves the quasi-definite system of
//   KktSystem (sparse LDLᵀ in AMD order, or the normal equations' Cholesky when
//   Settings::linear_system asks for it; regularised, iteratively refined):
//   one factorisation, an affine (predictor) solve, then a corrector solve
//   with centring σ = (μ_aff/μ)³;
// * termination is judged on the original, unscaled problem with the same
//   residuals as every backend (compute_residuals);
// * infeasibility is recognised from certificates, not from running out of
//   iterations: when the problem is primal infeasible the multipliers diverge
//   along a Farkas ray ŷ with Cᵀŷ ≈ 0 and a positive support value, when it is
//   unbounded the steps align with a ray d with Pd ≈ 0, qᵀd < 0 that keeps the
//   constraints. Both are tested every iteration.
#pragma once

#include "oba/qp/kkt_system.h"
#include "oba/qp/solver.h"
#include "oba/qp/standard_form.h"

namespace oba::qp {

class InteriorPointSolver final : public Solver {
 public:
  std::string_view name() const override { return "oba"; }
  Result solve(const Problem& problem) override;
  /// The next solve starts from x (pushed strictly inside its bounds) with
  /// multipliers taken from y and z. Only used when the sizes match.
  void set_warm_start(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& z) override;

  /// Symbolic analyses done by this solver object: equal to the number of
  /// solves only if no sparsity pattern was ever re-used.
  int symbolic_analyses() const { return kkt_.analyses(); }

 private:
  struct Direction {
    Eigen::VectorXd x, y_eq, s_lo, z_lo, s_hi, z_hi;
  };

  // The steps of solve, Mehrotra's predictor-corrector method: the sides of
  // each row and the starting point (cold, or from the warm start), the
  // optimality test, the predictor (the affine direction) giving the
  // centring target, the corrector (the combined direction) and the step.
  void start_iterate(const Problem& problem);
  bool converged(const Residuals& res) const;
  double centring_target(double mu);
  void correct(double target);
  void take_step();
  void initialise();
  bool warm_initialise(const Problem& problem);
  void compute_residuals_scaled();
  bool factorize();
  void solve_direction(const Eigen::VectorXd& rc_lo, const Eigen::VectorXd& rc_hi, Direction& d);
  double max_step(const Direction& d) const;
  double complementarity() const;
  bool primal_infeasibility_certificate() const;
  bool dual_infeasibility_certificate(const Eigen::VectorXd& dx) const;

  StandardForm form_;
  ResidualScratch residual_scratch_;  // every iteration's residuals, without allocating
  KktSystem kkt_;
  int total_ = 0;  // n + m
  // Masks of the sides present (1 or 0), and of the equality rows.
  Eigen::VectorXd has_lo_, has_hi_, is_eq_;
  int sides_ = 0;
  // Iterate.
  Eigen::VectorXd x_, y_hat_, s_lo_, z_lo_, s_hi_, z_hi_;
  // Residuals: r_d = P̄x + q̄ − Cᵀŷ, r_lo = v − s_lo − lo, r_hi = v + s_hi − hi, r_eq = v − lo.
  Eigen::VectorXd v_, r_d_, r_lo_, r_hi_, r_eq_;
  // Newton system pieces.
  Eigen::VectorXd dx_diag_, e_diag_, xi_, bx_, by_, w_, dv_, rc_lo_, rc_hi_;
  Direction affine_, combined_;
  double rho_ = 1e-8, delta_ = 1e-8;
  double last_solve_error_ = 0.0;
  // Warm start, in the original problem's units.
  Eigen::VectorXd warm_x_, warm_y_, warm_z_;
  bool has_warm_start_ = false;
};

}  // namespace oba::qp
