// The sparse LDLᵀ factorisation of a symmetric matrix already in its
// elimination order (KktSystem's quasi-definite K and NormalEquations'
// positive definite N, each permuted by AMD), with
// its storage kept from one pattern to the next: every array only grows,
// so that once it has met the largest system, analysing a new pattern and
// factoring allocate nothing (Eigen's SimplicialLDLT allocates at each
// analysis, and in each factorisation of more than 16,384 rows, whose
// scratch is beyond its stack limit).
//
// The method is the up-looking one of Davis's LDL (ACM TOMS 31, 2005): the
// symbolic analysis finds the elimination tree and the column counts of L;
// row k of L is a sparse triangular solve whose pattern is the rows
// reachable in the tree from the entries of column k of A. No pivoting: a
// quasi-definite matrix has an LDLᵀ in any symmetric order (kkt_system.h).
// Each row's updates are applied in the same order as Eigen's
// SimplicialLDLT applies them, so the factor and the solves are the same
// to the bit.
#pragma once

#include "oba/qp/problem.h"

#include <vector>

namespace oba::qp {

class SimplicialLdlt {
 public:
  /// The elimination tree and column counts of the upper triangle `a`
  /// (the storage of L itself is grown by the first factorize()).
  void analyse(const SparseView& a);

  /// Factors `a` (the analysed pattern). Returns false at a zero pivot,
  /// or, when `positive_definite` says that `a` should be, at the first
  /// pivot that is not positive and finite (no use finishing a factor that
  /// will be rejected: the caller raises the regularisation and retries).
  bool factorize(const SparseView& a, bool positive_definite = false);

  /// Solves L D Lᵀ x = b in place, after a factorisation that succeeded.
  void solve(Eigen::Ref<Eigen::VectorXd> x) const;

  /// D of the last factorisation (its first `size()` entries are valid).
  const std::vector<double>& diagonal() const { return d_; }
  int size() const { return n_; }

  /// Entries of column j of L below the diagonal (after analyse()).
  int column_entries(int j) const { return lp_[static_cast<std::size_t>(j) + 1] - lp_[static_cast<std::size_t>(j)]; }

 private:
  int n_ = 0;
  std::vector<int> parent_;  // elimination tree, −1 at a root
  std::vector<int> count_;   // entries of each column of L (while factoring: filled so far)
  std::vector<int> lp_;      // start of each column of L, and the end
  std::vector<int> li_;      // rows of L's entries
  std::vector<double> lx_;   // values of L's entries (unit diagonal not stored)
  std::vector<double> d_;
  // Factorisation scratch: row k's values, its pattern (a stack) and the
  // marks of the rows visited.
  std::vector<double> y_;
  std::vector<int> pattern_, mark_;
};

}  // namespace oba::qp
