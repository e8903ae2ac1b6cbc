#include "oba/qp/supernodal_cholesky.h"

#include <cholmod.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <new>

namespace oba::qp {

namespace {

std::size_t at(int k) { return static_cast<std::size_t>(k); }

using Block = Eigen::Map<Eigen::MatrixXd>;

}  // namespace

void SupernodalCholesky::analyse(const cholmod_sparse* a, cholmod_common* common) {
  // CHOLMOD's analysis in the matrix's own order (it comes already in a
  // fill-reducing one), supernodal, with the elimination tree postordered
  // so that each supernode's columns are contiguous.
  const int supernodal = common->supernodal, nmethods = common->nmethods, postorder = common->postorder;
  const int ordering = common->method[0].ordering;
  common->supernodal = CHOLMOD_SUPERNODAL;
  common->nmethods = 1;
  common->method[0].ordering = CHOLMOD_NATURAL;
  common->postorder = 1;
  cholmod_factor* symbolic = cholmod_analyze(const_cast<cholmod_sparse*>(a), common);
  common->supernodal = supernodal;
  common->nmethods = nmethods;
  common->postorder = postorder;
  common->method[0].ordering = ordering;
  if (symbolic == nullptr) throw std::bad_alloc();

  n_ = static_cast<int>(symbolic->n);
  supernodes_ = static_cast<int>(symbolic->nsuper);
  const auto* super = static_cast<const int*>(symbolic->super);
  const auto* pi = static_cast<const int*>(symbolic->pi);
  const auto* s = static_cast<const int*>(symbolic->s);
  const auto* perm = static_cast<const int*>(symbolic->Perm);
  first_column_.assign(super, super + supernodes_ + 1);
  rows_begin_.assign(pi, pi + supernodes_ + 1);
  rows_.assign(s, s + pi[supernodes_]);
  perm_.assign(perm, perm + n_);
  const std::size_t update_size = symbolic->maxcsize, below_size = symbolic->maxesize;
  cholmod_free_factor(&symbolic, common);

  // Each supernode's rows below its columns, ascending (the factorisation
  // finds the rows a supernode passes to the next one as a contiguous run).
  supernode_of_.resize(at(n_));
  values_begin_.resize(at(supernodes_) + 1);
  values_begin_[0] = 0;
  for (int k = 0; k < supernodes_; ++k) {
    const int columns = first_column_[at(k) + 1] - first_column_[at(k)];
    const int rows = rows_begin_[at(k) + 1] - rows_begin_[at(k)];
    std::sort(rows_.begin() + rows_begin_[at(k)] + columns, rows_.begin() + rows_begin_[at(k) + 1]);
    for (int c = first_column_[at(k)]; c < first_column_[at(k) + 1]; ++c) supernode_of_[at(c)] = k;
    values_begin_[at(k) + 1] = values_begin_[at(k)] + static_cast<std::size_t>(rows) * static_cast<std::size_t>(columns);
  }
  values_.resize(values_begin_[at(supernodes_)]);

  // Where each stored entry (i, j) of a goes: L's entry (row, column) of
  // the permuted pair, in the supernode of the column.
  std::vector<int> inverse(at(n_));
  for (int k = 0; k < n_; ++k) inverse[at(perm_[at(k)])] = k;
  const auto* outer = static_cast<const int*>(a->p);
  const auto* inner = static_cast<const int*>(a->i);
  a_place_.resize(at(outer[n_]));
  for (int j = 0; j < n_; ++j) {
    for (int q = outer[j]; q < outer[j + 1]; ++q) {
      const int u = inverse[at(inner[q])], v = inverse[at(j)];
      const int row = std::max(u, v), column = std::min(u, v);
      const int k = supernode_of_[at(column)];
      const int first = first_column_[at(k)], columns = first_column_[at(k) + 1] - first;
      const int begin = rows_begin_[at(k)], rows = rows_begin_[at(k) + 1] - begin;
      int local = row - first;  // a row among the supernode's own columns
      if (local >= columns) {
        const auto below = rows_.begin() + begin + columns, end = rows_.begin() + begin + rows;
        local = columns + static_cast<int>(std::lower_bound(below, end, row) - below);
      }
      a_place_[at(q)] = values_begin_[at(k)] + static_cast<std::size_t>(column - first) * static_cast<std::size_t>(rows) +
                        static_cast<std::size_t>(local);
    }
  }

  next_row_.resize(at(supernodes_));
  head_.resize(at(supernodes_));
  link_.resize(at(supernodes_));
  relative_.resize(at(n_));
  update_.resize(static_cast<Eigen::Index>(std::max<std::size_t>(update_size, 1)), 1);
  work_.resize(n_ + static_cast<Eigen::Index>(below_size));
}

bool SupernodalCholesky::factorize(const cholmod_sparse* a) {
  std::fill(values_.begin(), values_.end(), 0.0);
  const auto* ax = static_cast<const double*>(a->x);
  for (std::size_t q = 0; q < a_place_.size(); ++q) values_[a_place_[q]] = ax[q];
  std::fill(head_.begin(), head_.end(), -1);

  for (int k = 0; k < supernodes_; ++k) {
    const int first = first_column_[at(k)], end_column = first_column_[at(k) + 1];
    const int columns = end_column - first;
    const int begin = rows_begin_[at(k)], rows = rows_begin_[at(k) + 1] - begin;
    for (int t = 0; t < rows; ++t) relative_[at(rows_[at(begin + t)])] = t;
    Block f(values_.data() + values_begin_[at(k)], rows, columns);

    // The updates of the supernodes whose next rows lie in these columns:
    // with D the rows of such a supernode from there on and D₁ those among
    // these columns, f −= D D₁ᵀ (the lower part), scattered by row.
    for (int d = head_[at(k)]; d != -1;) {
      const int next_d = link_[at(d)];
      const int d_begin = rows_begin_[at(d)], d_rows = rows_begin_[at(d) + 1] - d_begin;
      const int d_columns = first_column_[at(d) + 1] - first_column_[at(d)];
      const int p = next_row_[at(d)];
      int p_end = p;
      while (p_end < d_rows && rows_[at(d_begin + p_end)] < end_column) ++p_end;
      const int reach = d_rows - p, inside = p_end - p;
      const Block l_d(values_.data() + values_begin_[at(d)], d_rows, d_columns);
      if (update_.size() < static_cast<Eigen::Index>(reach) * inside) update_.resize(static_cast<Eigen::Index>(reach) * inside, 1);
      Block c(update_.data(), reach, inside);
      c.noalias() = l_d.middleRows(p, reach) * l_d.middleRows(p, inside).transpose();
      for (int cc = 0; cc < inside; ++cc) {
        const int column = rows_[at(d_begin + p + cc)] - first;
        for (int rr = cc; rr < reach; ++rr) f(relative_[at(rows_[at(d_begin + p + rr)])], column) -= c(rr, cc);
      }
      next_row_[at(d)] = p_end;
      if (p_end < d_rows) {
        const int target = supernode_of_[at(rows_[at(d_begin + p_end)])];
        link_[at(d)] = head_[at(target)];
        head_[at(target)] = d;
      }
      d = next_d;
    }

    // The diagonal block, then the rows below: f₂ ← f₂ L₁₁⁻ᵀ.
    auto diagonal = f.topRows(columns);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(diagonal);
    if (llt.info() != Eigen::Success) return false;
    for (int c = 0; c < columns; ++c) {
      if (!(std::isfinite(diagonal(c, c)) && diagonal(c, c) > 0.0)) return false;
    }
    if (rows > columns) {
      auto below = f.bottomRows(rows - columns);
      diagonal.transpose().triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(below);
      next_row_[at(k)] = columns;
      const int target = supernode_of_[at(rows_[at(begin + columns)])];
      link_[at(k)] = head_[at(target)];
      head_[at(target)] = k;
    }
  }
  return true;
}

void SupernodalCholesky::solve(Eigen::Ref<Eigen::VectorXd> b) {
  auto x = work_.head(n_);
  for (int k = 0; k < n_; ++k) x[k] = b[perm_[at(k)]];
  // L y = Pb, supernode by supernode; then Lᵀ z = y backwards.
  for (int k = 0; k < supernodes_; ++k) {
    const int first = first_column_[at(k)], columns = first_column_[at(k) + 1] - first;
    const int begin = rows_begin_[at(k)], rows = rows_begin_[at(k) + 1] - begin;
    const Block f(values_.data() + values_begin_[at(k)], rows, columns);
    auto own = x.segment(first, columns);
    f.topRows(columns).triangularView<Eigen::Lower>().solveInPlace(own);
    if (rows == columns) continue;
    auto product = work_.segment(n_, rows - columns);
    product.noalias() = f.bottomRows(rows - columns) * own;
    for (int t = columns; t < rows; ++t) x[rows_[at(begin + t)]] -= product[t - columns];
  }
  for (int k = supernodes_ - 1; k >= 0; --k) {
    const int first = first_column_[at(k)], columns = first_column_[at(k) + 1] - first;
    const int begin = rows_begin_[at(k)], rows = rows_begin_[at(k) + 1] - begin;
    const Block f(values_.data() + values_begin_[at(k)], rows, columns);
    auto own = x.segment(first, columns);
    if (rows > columns) {
      auto gathered = work_.segment(n_, rows - columns);
      for (int t = columns; t < rows; ++t) gathered[t - columns] = x[rows_[at(begin + t)]];
      own.noalias() -= f.bottomRows(rows - columns).transpose() * gathered;
    }
    f.topRows(columns).transpose().triangularView<Eigen::Upper>().solveInPlace(own);
  }
  for (int k = 0; k < n_; ++k) b[perm_[at(k)]] = x[k];
}

}  // namespace oba::qp
