#include "oba/qp/simplicial_ldlt.h"

#include <cmath>

namespace oba::qp {

namespace {

std::size_t at(int k) { return static_cast<std::size_t>(k); }

}  // namespace

void SimplicialLdlt::analyse(const SparseView& a) {
  n_ = static_cast<int>(a.rows());
  parent_.resize(at(n_));
  count_.resize(at(n_));
  mark_.resize(at(n_));
  lp_.resize(at(n_) + 1);
  // Row k of L holds every row reachable in the tree from the entries
  // A(i, k), i < k; the first visit of a row without a parent makes k its
  // parent.
  for (int k = 0; k < n_; ++k) {
    parent_[at(k)] = -1;
    mark_[at(k)] = k;
    count_[at(k)] = 0;
    for (SparseView::InnerIterator it(a, k); it; ++it) {
      for (int i = static_cast<int>(it.row()); i < k && mark_[at(i)] != k; i = parent_[at(i)]) {
        if (parent_[at(i)] == -1) parent_[at(i)] = k;
        ++count_[at(i)];
        mark_[at(i)] = k;
      }
    }
  }
  lp_[0] = 0;
  for (int k = 0; k < n_; ++k) lp_[at(k) + 1] = lp_[at(k)] + count_[at(k)];
  d_.resize(at(n_));
  y_.resize(at(n_));
  pattern_.resize(at(n_));
}

bool SimplicialLdlt::factorize(const SparseView& a, bool positive_definite) {
  // L's entries are sized here rather than by analyse(): a caller that
  // wants only the column counts (NormalEquations, choosing its supernodal
  // factorisation) does not grow them.
  li_.resize(at(lp_[at(n_)]));
  lx_.resize(at(lp_[at(n_)]));
  for (int k = 0; k < n_; ++k) {
    // The pattern of row k, in topological order: each entry's path up the
    // tree to a row already visited, pushed so that a row comes before its
    // ancestors.
    y_[at(k)] = 0.0;
    int top = n_;
    mark_[at(k)] = k;
    count_[at(k)] = 0;
    for (SparseView::InnerIterator it(a, k); it; ++it) {
      int i = static_cast<int>(it.row());
      if (i > k) continue;
      y_[at(i)] += it.value();
      int length = 0;
      for (; mark_[at(i)] != k; i = parent_[at(i)]) {
        pattern_[at(length++)] = i;
        mark_[at(i)] = k;
      }
      while (length > 0) pattern_[at(--top)] = pattern_[at(--length)];
    }
    // Row k of L by the sparse triangular solve, and D(k, k).
    double d = y_[at(k)];
    y_[at(k)] = 0.0;
    for (; top < n_; ++top) {
      const int i = pattern_[at(top)];
      const double yi = y_[at(i)];
      y_[at(i)] = 0.0;
      const double l_ki = yi / d_[at(i)];
      const int end = lp_[at(i)] + count_[at(i)];
      for (int p = lp_[at(i)]; p < end; ++p) y_[at(li_[at(p)])] -= lx_[at(p)] * yi;
      d -= l_ki * yi;
      li_[at(end)] = k;
      lx_[at(end)] = l_ki;
      ++count_[at(i)];
    }
    d_[at(k)] = d;
    if (d == 0.0 || (positive_definite && !(d > 0.0 && std::isfinite(d)))) return false;
  }
  return true;
}

void SimplicialLdlt::solve(Eigen::Ref<Eigen::VectorXd> x) const {
  // L z = b (unit diagonal), by columns; a zero entry has nothing to pass on.
  for (int i = 0; i < n_; ++i) {
    const double xi = x[i];
    if (xi == 0.0) continue;
    for (int p = lp_[at(i)]; p < lp_[at(i) + 1]; ++p) x[li_[at(p)]] -= xi * lx_[at(p)];
  }
  // D w = z, by the reciprocal as Eigen's diagonal solve does.
  for (int i = 0; i < n_; ++i) x[i] = (1.0 / d_[at(i)]) * x[i];
  // Lᵀ x = w, by rows of Lᵀ (the columns of L).
  for (int i = n_ - 1; i >= 0; --i) {
    double xi = x[i];
    for (int p = lp_[at(i)]; p < lp_[at(i) + 1]; ++p) xi -= lx_[at(p)] * x[li_[at(p)]];
    x[i] = xi;
  }
}

}  // namespace oba::qp
