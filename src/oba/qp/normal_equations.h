// The reduced form of KktSystem's matrix, for problems whose rows are short:
// the rows are eliminated, leaving the normal equations
//
//   N = P + Dx + ρI + Aᵀ W A,   W = (E + δI)⁻¹   (n square, positive definite)
//
// which oba's simplicial LDLᵀ (simplicial_ldlt.h) factors, or, where the
// factor's columns are long (a large 3-D pile), the supernodal LLᵀ of
// supernodal_cholesky.h on Eigen's dense kernels. A position QP couples bodies only
// through its pairs (a row holds one body's variables and one pair's plane
// variables), so N is the body-block matrix of the contact graph plus a
// 3×3 block per pair, and the fill-reducing order (AMD) eliminates the pair
// blocks first, pair by pair. A row with k nonzeros puts a k×k clique into
// N: cheap for the position update's rows (nine nonzeros), ruinous for a
// long row or an equality through every contact of a body, which is why
// the general path (KktSystem's quasi-definite LDLᵀ) stays the default.
//
// The pattern of N, its AMD order (amd_ordering.h, the order cholmod_amd
// gives; N is stored already permuted, so that it is factored in place),
// the place of each product a_rc·a_rj among N's values and the symbolic
// analysis are kept while P's and A's patterns hold; an iteration only
// scatters W into N and refactors numerically. Every array only grows:
// once the object has met the largest system, a new pattern on the
// simplicial path allocates nothing (the supernodal path's analysis is
// CHOLMOD's, which allocates).
//
// One object per thread: CHOLMOD's workspace for the supernodal analysis
// lives in the object. A failed allocation inside CHOLMOD throws
// std::bad_alloc.
#pragma once

#include "oba/qp/amd_ordering.h"
#include "oba/qp/problem.h"
#include "oba/qp/storage.h"
#include "oba/qp/row_compressed.h"
#include "oba/qp/simplicial_ldlt.h"
#include "oba/qp/supernodal_cholesky.h"

#include <utility>
#include <vector>

struct cholmod_common_struct;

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
  SparseView matrix() const;
  // The same arrays as CHOLMOD reads them (the supernodal path).
  cholmod_sparse_struct cholmod_matrix();

  const SparseMatrix* P_ = nullptr;
  const SparseMatrix* A_ = nullptr;
  int n_ = 0, m_ = 0;
  bool analysed_ = false;  // an analysis is kept
  cholmod_common_struct* common_;
  // The upper triangle of N, permuted (compressed columns, sorted rows).
  std::vector<int> outer_, inner_;
  std::vector<double> values_;
  SimplicialLdlt ldlt_;
  bool supernodal_ = false;  // factored by supernodal_factor_ instead
  SupernodalCholesky supernodal_factor_;
  RowCompressed a_rows_;  // Aᵀ: column r is row r of A
  AmdOrdering amd_;       // N is stored as N(order, order), order = amd_.order()
  // N's values = P's entries + diagonal + Σ w_r · a_rc a_rj, each scattered to its place.
  std::vector<int> p_place_;         // place of each stored entry of P
  std::vector<int> diag_place_;      // place of N(j, j)
  std::vector<int> product_place_;   // place of each product a_rc · a_rj
  std::vector<int> product_row_;     // its row r
  std::vector<double> product_;      // its value
  // analyse()'s scratch: N's pattern unpermuted, a mark per row, the
  // inverse of the order, the permuted columns' next free places, the
  // unpermuted entry of each permuted one and its place, a column sorted.
  std::vector<int> pattern_outer_, pattern_inner_, mark_, position_, fill_, owner_, place_;
  std::vector<std::pair<int, int>> column_;
  // W's diagonal, the solves' products and right side in N's order: views
  // into storage_, which grows to the largest system met (carve, storage.h).
  Eigen::VectorXd storage_;
  VectorView w_{nullptr, 0}, ax_{nullptr, 0}, x_{nullptr, 0}, z_{nullptr, 0};
};

}  // namespace oba::qp
