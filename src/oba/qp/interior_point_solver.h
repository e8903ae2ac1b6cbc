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
  using Solver::solve;
  void solve(const Problem& problem, Result& result) override;
  /// The next solve starts from x (pushed strictly inside its bounds) with
  /// multipliers taken from y and z. Only used when the sizes match.
  void set_warm_start(Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<const Eigen::VectorXd> y,
                      Eigen::Ref<const Eigen::VectorXd> z) override;

  /// Symbolic analyses done by this solver object: equal to the number of
  /// solves only if no sparsity pattern was ever re-used.
  int symbolic_analyses() const { return kkt_.analyses(); }

 private:
  struct Direction {
    VectorView x{nullptr, 0}, y_eq{nullptr, 0}, s_lo{nullptr, 0}, z_lo{nullptr, 0}, s_hi{nullptr, 0},
        z_hi{nullptr, 0};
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
  void solve_direction(const VectorView& rc_lo, const VectorView& rc_hi, Direction& d);
  double max_step(const Direction& d) const;
  double complementarity() const;
  bool primal_infeasibility_certificate();
  bool dual_infeasibility_certificate(const VectorView& dx);

  StandardForm form_;
  ResidualScratch residual_scratch_;  // every iteration's residuals, without allocating
  KktSystem kkt_;
  int total_ = 0;  // n + m
  // Every vector below is a view of the present QP's size into storage_,
  // which grows to the largest QP met (carve): no allocation once warm.
  Eigen::VectorXd storage_;
  // Masks of the sides present (1 or 0), and of the equality rows.
  VectorView has_lo_{nullptr, 0}, has_hi_{nullptr, 0}, is_eq_{nullptr, 0};
  int sides_ = 0;
  // Iterate.
  VectorView x_{nullptr, 0}, y_hat_{nullptr, 0}, s_lo_{nullptr, 0}, z_lo_{nullptr, 0}, s_hi_{nullptr, 0},
      z_hi_{nullptr, 0};
  // Residuals: r_d = P̄x + q̄ − Cᵀŷ, r_lo = v − s_lo − lo, r_hi = v + s_hi − hi, r_eq = v − lo.
  VectorView v_{nullptr, 0}, r_d_{nullptr, 0}, r_lo_{nullptr, 0}, r_hi_{nullptr, 0}, r_eq_{nullptr, 0};
  // Newton system pieces, and the certificates' products.
  VectorView dx_diag_{nullptr, 0}, e_diag_{nullptr, 0}, xi_{nullptr, 0}, bx_{nullptr, 0}, by_{nullptr, 0},
      w_{nullptr, 0}, dv_{nullptr, 0}, rc_lo_{nullptr, 0}, rc_hi_{nullptr, 0}, product_n_{nullptr, 0},
      product_m_{nullptr, 0};
  Direction affine_, combined_;
  double rho_ = 1e-8, delta_ = 1e-8;
  double last_solve_error_ = 0.0;
  // Warm start, in the original problem's units, in the heads of buffers
  // that only grow (grown_head), of these sizes.
  Eigen::VectorXd warm_x_, warm_y_, warm_z_;
  Eigen::Index warm_n_ = 0, warm_m_ = 0;
  bool has_warm_start_ = false;
};

}  // namespace oba::qp
