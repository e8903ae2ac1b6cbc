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
// in the fill-reducing (AMD) order, with an index map from each diagonal entry
// to its place in the permuted storage; an iteration only rewrites those
// values and refactors numerically. The symbolic analysis is kept across
// solves whose P and A have the same pattern (the simulation re-solves with
// the same close pairs), so re-solving pays only the numeric work.
//
// LinearSystem::NormalEquations instead eliminates the rows and factors the
// positive definite normal equations (normal_equations.h), for problems of
// short rows such as the simulation's stage QPs; the refinement against the
// unregularised K is the same.
#pragma once

#include "oba/qp/normal_equations.h"
#include "oba/qp/problem.h"
#include "oba/qp/solver.h"

#include <Eigen/SparseCholesky>

#include <vector>

namespace oba::qp {

// SimplicialLDLT of a matrix already in its elimination order (NaturalOrdering),
// factored in place: Eigen's factorize() would first copy it into a fresh
// matrix, an allocation per factorisation.
class InOrderLdlt : public Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper, Eigen::NaturalOrdering<int>> {
 public:
  void factorize_in_order(const SparseMatrix& a) { factorize_preordered<true>(a); }
};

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
  void multiply_unregularised(const Eigen::VectorXd& v, Eigen::VectorXd& out) const;
  void setup_quasi_definite(const SparseMatrix& P, const SparseMatrix& A, bool reuse);
  // correction_ = K⁻¹ residual_ with the regularised factorisation.
  void solve_regularised();

  LinearSystem form_ = LinearSystem::QuasiDefinite;
  NormalEquations normal_;

  int n_ = 0, m_ = 0;
  const SparseMatrix* P_ = nullptr;
  const SparseMatrix* A_ = nullptr;
  SparseMatrix unpermuted_;          // upper triangle of K in the original order
  SparseMatrix kkt_;                 // permuted upper triangle of K
  std::vector<int> row_outer_, row_fill_, row_col_;  // A compressed by row
  std::vector<double> row_value_;
  std::vector<int> diagonal_index_;  // place of K(k,k) in unpermuted_
  std::vector<int> value_map_;       // entry of the unpermuted K -> place in kkt_'s values
  std::vector<int> diag_position_;   // place of K(k,k) in kkt_'s values, k in original order
  Eigen::VectorXd base_diagonal_;    // diagonal of [P 0; 0 0]
  Eigen::VectorXd dx_, e_;           // current diagonals (heads), for refinement
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm_, perm_inverse_;
  InOrderLdlt ldlt_;
  // Patterns of the last setup, to detect re-use.
  std::vector<int> p_outer_, p_inner_, a_outer_, a_inner_;
  bool analysed_ = false;
  int analyses_ = 0;
  // Work vectors.
  Eigen::VectorXd rhs_, sol_, residual_, correction_, permuted_, product_;
};

}  // namespace oba::qp
