// The reduced form of KktSystem's matrix, for problems whose rows are short:
// the rows are eliminated, leaving the normal equations
//
//   N = P + Dx + ρI + Aᵀ W A,   W = (E + δI)⁻¹   (n square, positive definite)
//
// which CHOLMOD's simplicial LLᵀ factors, or, where the factor's columns
// are long (a large 3-D pile), the supernodal LLᵀ of supernodal_cholesky.h
// on Eigen's dense kernels. A position QP couples bodies only
// through its pairs (a row holds one body's variables and one pair's plane
// variables), so N is the body-block matrix of the contact graph plus a
// 3×3 block per pair, and the fill-reducing order (AMD) eliminates the pair
// blocks first, pair by pair. A row with k nonzeros puts a k×k clique into
// N: cheap for the position update's rows (nine nonzeros), ruinous for a
// long row or an equality through every contact of a body, which is why
// the general path (KktSystem's quasi-definite LDLᵀ) stays the default.
//
// The pattern of N, its AMD order (N is stored already permuted, so that
// CHOLMOD factors it in place), the place of each product a_rc·a_rj among
// N's values and the symbolic analysis are kept while P's and A's patterns
// hold; an iteration only scatters W into N and refactors numerically.
//
// One object per thread: CHOLMOD's workspace lives in the object. A failed
// allocation inside CHOLMOD throws std::bad_alloc.
#pragma once

#include "oba/qp/problem.h"
#include "oba/qp/solver.h"
#include "oba/qp/row_compressed.h"
#include "oba/qp/supernodal_cholesky.h"

#include <vector>

struct cholmod_common_struct;
struct cholmod_sparse_struct;
struct cholmod_factor_struct;
struct cholmod_dense_struct;

namespace oba::qp {

class NormalEquations {
 public:
  NormalEquations();
  ~NormalEquations();
  NormalEquations(const NormalEquations&) = delete;
  NormalEquations& operator=(const NormalEquations&) = delete;

  /// Prepares for P (n×n, upper triangle) and A (m×n); `reuse` says that
  /// their patterns are those of the previous call, whose analysis is kept.
  /// Returns whether a symbolic analysis was done.
  bool setup(const SparseMatrix& P, const SparseMatrix& A, bool reuse);

  /// Factors N for the diagonals of K (see kkt_system.h). Returns false when
  /// N is not numerically positive definite.
  bool factorize(Eigen::Ref<const Eigen::VectorXd> dx, Eigen::Ref<const Eigen::VectorXd> e, double rho, double delta);

  /// Whether the last analysis chose the supernodal factorisation.
  bool supernodal() const { return supernodal_; }

  /// Solves the regularised K [x; y] = [bx; by]: N x = bx + AᵀW by, y = W(Ax − by).
  void solve(const Eigen::Ref<const Eigen::VectorXd>& bx, const Eigen::Ref<const Eigen::VectorXd>& by,
             Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> y);

 private:
  void analyse(const SparseMatrix& P);
  // z ← N⁻¹ z on the simplicial factor (z in N's order).
  void solve_simplicial(double* z) const;
  void release();

  const SparseMatrix* P_ = nullptr;
  const SparseMatrix* A_ = nullptr;
  int n_ = 0, m_ = 0;
  cholmod_common_struct* common_;
  cholmod_sparse_struct* matrix_ = nullptr;  // upper triangle of N, CHOLMOD's storage
  cholmod_factor_struct* factor_ = nullptr;  // the simplicial factor, or null
  bool supernodal_ = false;                   // factored by supernodal_factor_ instead
  SupernodalCholesky supernodal_factor_;
  cholmod_dense_struct* rhs_ = nullptr;  // the solves' vector, in N's order
  RowCompressed a_rows_;  // Aᵀ: column r is row r of A
  std::vector<int> order_;           // N is stored as N(order_, order_) (AMD)
  // N's values = P's entries + diagonal + Σ w_r · a_rc a_rj, each scattered to its place.
  std::vector<int> p_place_;         // place of each stored entry of P
  std::vector<int> diag_place_;      // place of N(j, j)
  std::vector<int> product_place_;   // place of each product a_rc · a_rj
  std::vector<int> product_row_;     // its row r
  std::vector<double> product_;      // its value
  // W's diagonal and the solves' products: views into storage_, which grows
  // to the largest system met (carve, solver.h).
  Eigen::VectorXd storage_;
  VectorView w_{nullptr, 0}, ax_{nullptr, 0}, x_{nullptr, 0};
};

}  // namespace oba::qp
