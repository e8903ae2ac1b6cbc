// The linear system at the heart of the interior-point method (one
// factorisation, two solves per iteration):
//
//   K = [ P + Dx + ρI     Aᵀ       ]   (n + m square, symmetric quasi-definite)
//       [ A            −(E + δI)   ]
//
// Dx ≥ 0 (n) and E ≥ 0 (m) are diagonals that change every iteration; P and A
// do not change during a solve. The regularisations ρ, δ > 0 make K
// quasi-definite, so an LDLᵀ factorisation exists for any symmetric ordering
// (Vanderbei 1995) and no pivoting is needed; solves are then refined against
// the unregularised matrix, so ρ and δ cost accuracy only through the number
// of refinement steps.
//
// Following OSQP's kkt.h, the matrix is assembled once per sparsity pattern,
// in the fill-reducing order (AMD, amd_ordering.h), with an index map from
// each diagonal entry to its place in the permuted storage; an iteration
// only rewrites those values and refactors numerically. The symbolic analysis is kept across
// solves whose P and A have the same pattern (the simulation re-solves with
// the same close pairs), so re-solving pays only the numeric work.
//
// LinearSystem::NormalEquations instead eliminates the rows and factors the
// positive definite normal equations (normal_equations.h), for problems of
// short rows such as the simulation's stage QPs; the refinement against the
// unregularised K is the same.
#pragma once

#include "oba/qp/amd_ordering.h"
#include "oba/qp/normal_equations.h"
#include "oba/qp/problem.h"
#include "oba/qp/solver.h"

#include "oba/qp/row_compressed.h"
#include "oba/qp/simplicial_ldlt.h"

#include <vector>

namespace oba::qp {

class KktSystem {
 public:
  /// Prepares for matrices P (n×n, upper triangle) and A (m×n), factored in
  /// the given form. Re-uses the symbolic analysis when the form and the
  /// patterns match the previous call's.
  void setup(const SparseMatrix& P, const SparseMatrix& A, LinearSystem form = LinearSystem::QuasiDefinite);

  /// Factors K for the given diagonals. Returns false when the factorisation
  /// broke down (a zero pivot, or pivots of the wrong sign: K is not
  /// quasi-definite in floating point); the caller raises ρ, δ and retries.
  bool factorize(Eigen::Ref<const Eigen::VectorXd> dx, Eigen::Ref<const Eigen::VectorXd> e, double rho, double delta);

  /// Solves K₀ [x; y] = [bx; by] with K₀ the unregularised matrix (ρ = δ = 0),
  /// by the regularised factorisation plus iterative refinement (until the
  /// relative residual is 1e-15, stops falling, or is 1e-14 and no longer
  /// halves: docs/qp.md). x and y have the sizes n and m. Returns the
  /// relative residual ‖K₀ sol − b‖∞ / max(1, ‖b‖∞) reached.
  double solve(Eigen::Ref<const Eigen::VectorXd> bx, Eigen::Ref<const Eigen::VectorXd> by, Eigen::Ref<Eigen::VectorXd> x,
               Eigen::Ref<Eigen::VectorXd> y, int max_refinement_steps = 10);

  /// Whether setup(P, A, form) would keep the present analysis.
  bool analysed_for(const SparseMatrix& P, const SparseMatrix& A, LinearSystem form = LinearSystem::QuasiDefinite) const;

  /// Number of symbolic analyses done so far (tests check the re-use).
  int analyses() const { return analyses_; }

 private:
  void multiply_unregularised(const VectorView& v, VectorView& out) const;
  void setup_quasi_definite(const SparseMatrix& P, const SparseMatrix& A, bool reuse);
  // The permuted K's pattern and value_map_ from K's and the order.
  void permute();
  SparseView kkt() const;
  // correction_ = K⁻¹ residual_ with the regularised factorisation.
  void solve_regularised();

  LinearSystem form_ = LinearSystem::QuasiDefinite;
  NormalEquations normal_;

  int n_ = 0, m_ = 0;
  const SparseMatrix* P_ = nullptr;
  const SparseMatrix* A_ = nullptr;
  // The upper triangle of K in the original order, and permuted (compressed
  // columns, on arrays that only grow).
  std::vector<int> k_outer_, k_inner_;
  std::vector<double> k_value_;
  std::vector<int> kkt_outer_, kkt_inner_;
  std::vector<double> kkt_value_;
  std::vector<int> column_fill_;  // permute()'s next free place per column
  RowCompressed a_rows_;  // Aᵀ: column i is row i of A
  std::vector<int> diagonal_index_;  // place of K(k,k) in k_inner_ and k_value_
  std::vector<int> value_map_;       // entry of the unpermuted K -> place in kkt_'s values
  std::vector<int> diag_position_;   // place of K(k,k) in kkt_'s values, k in original order
  Eigen::VectorXd base_diagonal_;    // diagonal of [P 0; 0 0]
  Eigen::VectorXd dx_, e_;           // current diagonals (heads), for refinement
  AmdOrdering amd_;            // row c of the permuted K is row amd_.order()[c] of K
  std::vector<int> position_;  // and row c of K is row position_[c] of the permuted K
  SimplicialLdlt ldlt_;
  bool factored_ = false;  // the last factorize() succeeded
  // Patterns of the last setup, to detect re-use.
  std::vector<int> p_outer_, p_inner_, a_outer_, a_inner_;
  bool analysed_ = false;
  int analyses_ = 0;
  // Work vectors of n + m entries, views into storage_, which grows to the
  // largest system met (carve, storage.h).
  Eigen::VectorXd storage_;
  VectorView rhs_{nullptr, 0}, sol_{nullptr, 0}, residual_{nullptr, 0}, correction_{nullptr, 0},
      permuted_{nullptr, 0}, product_{nullptr, 0};
};

}  // namespace oba::qp
