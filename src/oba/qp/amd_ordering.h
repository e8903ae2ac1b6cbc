// The approximate minimum degree (AMD) order of a symmetric sparsity
// pattern (Amestoy, Davis and Duff, SIAM J. Matrix Anal. Appl. 17, 1996),
// by SuiteSparse's `amd_2`, with every workspace array owned by the object
// and only grown: once it has met the largest pattern, ordering a new one
// allocates nothing. (`amd_order` and `cholmod_amd` allocate their copy of
// the pattern and their workspace on every call, Eigen's AMDOrdering its
// own copies.)
//
// The input to `amd_2` is built as `cholmod_amd` builds it (CHOLMOD's
// `cholmod_copy` of a symmetric matrix in mode −2): both triangles without
// the diagonal, column k holding the rows i < k of the given column k in
// their stored order, then the columns j > k whose upper part holds k, in
// increasing j; the elbow room is nnz/2 + n; and AMD's default controls
// (amd_defaults: a row of more than max(16, 10·√n) entries is dense;
// aggressive absorption), which are CHOLMOD's defaults too. So the order is the one `cholmod_amd` gives for the same
// upper triangle.
#pragma once

#include <span>
#include <vector>

namespace oba::qp {

class AmdOrdering {
 public:
  AmdOrdering();

  /// Orders the n×n symmetric matrix whose upper triangle has the pattern
  /// `outer` (n + 1 column starts) and `inner` (row indices, no duplicates
  /// within a column). Entries below the diagonal are ignored, as is the
  /// diagonal.
  void compute(int n, std::span<const int> outer, std::span<const int> inner);

  /// Row k of the permuted matrix is row order()[k] of the given one.
  std::span<const int> order() const { return {last_.data(), static_cast<std::size_t>(n_)}; }

 private:
  int n_ = 0;
  std::vector<double> control_;
  // amd_2's arguments: the pattern (column starts, lengths, rows with
  // elbow room) and its workspaces of n entries; last_ is its output.
  std::vector<int> pe_, len_, iw_;
  std::vector<int> nv_, next_, last_, head_, elen_, degree_, w_;
};

}  // namespace oba::qp
