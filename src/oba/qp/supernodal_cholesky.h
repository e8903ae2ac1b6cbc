// A supernodal Cholesky factorisation LLᵀ = PAPᵀ of a sparse symmetric
// positive definite matrix: CHOLMOD's symbolic analysis (its supernodes,
// their row patterns, its relaxed amalgamation), and a numeric
// factorisation and solves of its own, on Eigen's dense kernels.
//
// Why not CHOLMOD's numeric supernodal factorisation: it calls the system
// BLAS, which is Debian's reference BLAS unless the machine was changed (a
// tenth of Eigen's speed on these dense blocks), and it assembles on OpenMP
// threads. A simplicial factorisation (CHOLMOD's, or SimplicialLdlt, which
// the normal equations use below the supernodal switch) does its work one
// scalar column at a time, which is what the large fronts of a 3-D pile
// (a thousand cubes, the Hourglass's spheres) make slow: there it took most
// of a frame (docs/qp.md).
//
// The factorisation is left-looking: each supernode, in order, gathers the
// updates of the earlier supernodes whose rows reach into its columns
// (one dense product each), factors its diagonal block (dense LLᵀ) and
// solves its rows below (dense triangular solve). Everything is computed in
// one fixed order, so the results are bit-identical run to run and on any
// number of threads. Storage is kept across factorisations of the same
// pattern: after analyse(), factorize() and solve() allocate nothing.
#pragma once

#include <Eigen/Core>

#include <vector>

struct cholmod_common_struct;
struct cholmod_sparse_struct;

namespace oba::qp {

class SupernodalCholesky {
 public:
  /// Symbolic analysis of the upper triangle `a` (CHOLMOD storage, stype 1,
  /// sorted columns), in the order it stands (`common` is asked for the
  /// natural ordering; its other settings are restored). Keeps nothing of
  /// `a` but its pattern's map into the factor.
  void analyse(const cholmod_sparse_struct* a, cholmod_common_struct* common);

  /// Factors the matrix of analyse()'s pattern with `a`'s values. Returns
  /// false when it is not numerically positive definite.
  bool factorize(const cholmod_sparse_struct* a);

  /// Solves A x = b in place (b in a's order).
  void solve(Eigen::Ref<Eigen::VectorXd> b);

  int size() const { return n_; }
  /// Entries of L (the supernodes' dense blocks, amalgamation zeros included).
  std::size_t factor_entries() const { return values_.size(); }

 private:
  int n_ = 0;
  int supernodes_ = 0;
  std::vector<int> first_column_;  // per supernode, and n at the end
  std::vector<int> rows_begin_;    // per supernode: its rows in rows_ from here (and the end)
  std::vector<int> rows_;          // the supernodes' row indices: its own columns, then below, ascending
  std::vector<std::size_t> values_begin_;  // per supernode: its column-major block in values_
  std::vector<int> perm_;          // row k of PAPᵀ is row perm_[k] of A
  std::vector<int> supernode_of_;  // per column of L
  std::vector<std::size_t> a_place_;  // per stored entry of a: its place in values_
  std::vector<double> values_;
  // Factorisation scratch: per supernode the next row of it still to be
  // used and the list of supernodes waiting to update one; per row its
  // place in the current supernode; the update block.
  std::vector<int> next_row_, head_, link_, relative_;
  Eigen::MatrixXd update_;
  Eigen::VectorXd work_;
};

}  // namespace oba::qp
