#include "oba/qp/normal_equations.h"

#include <cholmod.h>

#include "oba/qp/cholmod_view.h"

#include <algorithm>
#include <new>

namespace oba::qp {

namespace {

std::size_t at(int k) { return static_cast<std::size_t>(k); }

// CHOLMOD reports a failed allocation by a null result (or false); the
// solver's callers see it as the standard library would report it.
template <typename T>
T* allocated(T* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

// The least ρ of N. Eliminating the rows puts W = 1/(E + δ), up to 1/δ, on
// the rows the iterates press against, next to variables that have no
// curvature (the position QP's plane variables) and only ρ on their
// diagonal once their pair's rows go slack. At the solver's ρ = 1e-10 that
// gap left N too ill-conditioned for the refinement on infeasible QPs,
// whose multipliers diverge (1 of 60 random infeasible position QPs ran to
// the iteration limit, tests/qp/normal_equations_test.cpp); at 1e-9 all
// were proven infeasible, and the refinement against the unregularised
// matrix removes ρ from the answer either way.
constexpr double kMinPrimalRegularisation = 1e-8;

// Factors whose columns are long enough that dense kernels pay go to the
// supernodal factorisation: flops per entry of L at least this, CHOLMOD's
// own default for the same choice (supernodal_switch). Below it, the
// supernodes are a few columns wide and the simplicial factorisation is as
// fast (docs/qp.md).
constexpr double kSupernodalSwitch = 40.0;

}  // namespace

NormalEquations::NormalEquations() : common_(new cholmod_common) {
  cholmod_start(common_);
  // A failed factorisation is an answer here (the caller raises the
  // regularisation), not something to print.
  common_->print = 0;
  common_->error_handler = nullptr;
  // Simplicial LLᵀ by CHOLMOD, or the supernodal one of supernodal_cholesky.h
  // for factors with long columns (analyse()). Not CHOLMOD's supernodal
  // factorisation: it runs its assembly on OpenMP threads and its kernels
  // on the system BLAS (docs/qp.md).
  common_->supernodal = CHOLMOD_SIMPLICIAL;
  common_->final_ll = 1;
  // The matrix is handed over already in AMD order (analyse()), so that
  // CHOLMOD factors it as it stands instead of permuting a copy each time.
  common_->nmethods = 1;
  common_->method[0].ordering = CHOLMOD_NATURAL;
  common_->postorder = 0;
}

NormalEquations::~NormalEquations() {
  release();
  cholmod_finish(common_);
  delete common_;
}

void NormalEquations::release() {
  cholmod_free_sparse(&matrix_, common_);
  cholmod_free_factor(&factor_, common_);
  cholmod_free_dense(&rhs_, common_);
}

bool NormalEquations::setup(const SparseMatrix& P, const SparseMatrix& A, bool reuse) {
  P_ = &P;
  A_ = &A;
  n_ = static_cast<int>(P.cols());
  m_ = static_cast<int>(A.rows());
  a_rows_.assign(A);
  const bool analysed = !reuse || matrix_ == nullptr;
  if (analysed) analyse(P);
  const SparseView a_rows = a_rows_.view();  // column r: row r of A
  // The products a_rc · a_rj (c ≤ j), in the order analyse() placed them:
  // by column j, then by row r of column j, then by c along row r.
  product_.resize(product_place_.size());
  std::size_t k = 0;
  for (int j = 0; j < n_; ++j)
    for (SparseMatrix::InnerIterator rj(A, j); rj; ++rj)
      for (SparseView::InnerIterator rc(a_rows, static_cast<int>(rj.row())); rc && rc.row() <= j; ++rc)
        product_[k++] = rc.value() * rj.value();
  carve(storage_, {{&w_, m_}, {&ax_, m_}, {&x_, n_}});
  return analysed;
}

void NormalEquations::analyse(const SparseMatrix& P) {
  release();
  const SparseView a_rows = a_rows_.view();  // column r: row r of A
  // The upper triangle of N unpermuted, column by column: the diagonal, P's
  // entries, and c ≤ j for every row r through j and c on r. A marker per
  // row index makes each column's set without sorting the products.
  std::vector<int> outer(at(n_) + 1, 0), inner;
  std::vector<int> mark(at(n_), -1);
  for (int j = 0; j < n_; ++j) {
    const std::size_t begin = inner.size();
    auto add = [&](int i) {
      if (mark[at(i)] == j) return;
      mark[at(i)] = j;
      inner.push_back(i);
    };
    add(j);
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) add(static_cast<int>(it.row()));
    for (SparseMatrix::InnerIterator rj(*A_, j); rj; ++rj)
      for (SparseView::InnerIterator rc(a_rows, static_cast<int>(rj.row())); rc && rc.row() <= j; ++rc)
        add(static_cast<int>(rc.row()));
    std::sort(inner.begin() + static_cast<std::ptrdiff_t>(begin), inner.end());
    outer[at(j) + 1] = static_cast<int>(inner.size());
  }
  const int entries = static_cast<int>(inner.size());

  // Fill-reducing order (AMD) of that pattern.
  cholmod_sparse pattern = upper_triangle_view(n_, outer.data(), inner.data());
  std::vector<int> order(at(n_)), position(at(n_));
  if (cholmod_amd(&pattern, nullptr, 0, order.data(), common_) == 0) throw std::bad_alloc();
  for (int k = 0; k < n_; ++k) position[at(order[at(k)])] = k;

  // The same entries in that order: entry (i, j) goes to (min, max) of
  // (position i, position j); counted by column, then each column sorted.
  matrix_ = allocated(cholmod_allocate_sparse(static_cast<std::size_t>(n_), static_cast<std::size_t>(n_),
                                              static_cast<std::size_t>(entries), /*sorted=*/1, /*packed=*/1,
                                              /*stype=*/1, CHOLMOD_REAL, common_));
  auto* new_outer = static_cast<int*>(matrix_->p);
  auto* new_inner = static_cast<int*>(matrix_->i);
  std::fill(new_outer, new_outer + n_ + 1, 0);
  auto permuted = [&](int q, int j) {
    const int a = position[at(inner[at(q)])], b = position[at(j)];
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  for (int j = 0; j < n_; ++j)
    for (int q = outer[at(j)]; q < outer[at(j) + 1]; ++q) ++new_outer[permuted(q, j).second + 1];
  for (int k = 0; k < n_; ++k) new_outer[k + 1] += new_outer[k];
  std::vector<int> fill(new_outer, new_outer + n_), owner(at(entries));
  for (int j = 0; j < n_; ++j)
    for (int q = outer[at(j)]; q < outer[at(j) + 1]; ++q) {
      const auto [row, col] = permuted(q, j);
      const int slot = fill[at(col)]++;
      new_inner[slot] = row;
      owner[at(slot)] = q;
    }
  // Sort each column by row, carrying the unpermuted entry along.
  std::vector<std::pair<int, int>> column;
  std::vector<int> place(at(entries));
  for (int k = 0; k < n_; ++k) {
    column.clear();
    for (int s = new_outer[k]; s < new_outer[k + 1]; ++s) column.emplace_back(new_inner[s], owner[at(s)]);
    std::sort(column.begin(), column.end());
    for (std::size_t t = 0; t < column.size(); ++t) {
      const int slot = new_outer[k] + static_cast<int>(t);
      new_inner[slot] = column[t].first;
      place[at(column[t].second)] = slot;
    }
  }
  order_ = std::move(order);

  // Where each contribution goes, in setup()'s order of the products.
  diag_place_.resize(at(n_));
  p_place_.clear();
  product_place_.clear();
  product_row_.clear();
  std::vector<int>& where = mark;  // where[i]: entry (i, j) of the current column j
  for (int j = 0; j < n_; ++j) {
    for (int q = outer[at(j)]; q < outer[at(j) + 1]; ++q) where[at(inner[at(q)])] = place[at(q)];
    diag_place_[at(j)] = where[at(j)];
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) p_place_.push_back(where[at(static_cast<int>(it.row()))]);
    for (SparseMatrix::InnerIterator rj(*A_, j); rj; ++rj)
      for (SparseView::InnerIterator rc(a_rows, static_cast<int>(rj.row())); rc && rc.row() <= j; ++rc) {
        product_place_.push_back(where[at(static_cast<int>(rc.row()))]);
        product_row_.push_back(static_cast<int>(rj.row()));
      }
  }
  factor_ = allocated(cholmod_analyze(matrix_, common_));
  rhs_ = allocated(cholmod_zeros(static_cast<std::size_t>(n_), 1, CHOLMOD_REAL, common_));
  // The factor's flops per entry, from its column counts.
  const auto* counts = static_cast<const int*>(factor_->ColCount);
  double entries_of_l = 0.0, flops = 0.0;
  for (int j = 0; j < n_; ++j) {
    entries_of_l += counts[j];
    flops += static_cast<double>(counts[j]) * counts[j];
  }
  supernodal_ = flops >= kSupernodalSwitch * entries_of_l;
  if (supernodal_) {
    cholmod_free_factor(&factor_, common_);
    supernodal_factor_.analyse(matrix_, common_);
  }
}

bool NormalEquations::factorize(Eigen::Ref<const Eigen::VectorXd> dx, Eigen::Ref<const Eigen::VectorXd> e, double rho,
                                double delta) {
  rho = std::max(rho, kMinPrimalRegularisation);
  auto* values = static_cast<double*>(matrix_->x);
  std::fill(values, values + static_cast<int*>(matrix_->p)[n_], 0.0);
  const double* p_values = P_->valuePtr();
  for (std::size_t q = 0; q < p_place_.size(); ++q) values[p_place_[q]] += p_values[q];
  for (int j = 0; j < n_; ++j) values[diag_place_[at(j)]] += dx[j] + rho;
  for (int r = 0; r < m_; ++r) w_[r] = 1.0 / (e[r] + delta);
  for (std::size_t k = 0; k < product_place_.size(); ++k)
    values[product_place_[k]] += w_[product_row_[k]] * product_[k];
  if (supernodal_) return supernodal_factor_.factorize(matrix_);
  cholmod_factorize(matrix_, factor_, common_);
  return common_->status == CHOLMOD_OK && static_cast<int>(factor_->minor) == n_ && factor_->is_ll != 0 &&
         factor_->is_super == 0;
}

void NormalEquations::solve(const Eigen::Ref<const Eigen::VectorXd>& bx, const Eigen::Ref<const Eigen::VectorXd>& by,
                            Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> y) {
  // N x = bx + AᵀW by, in N's order.
  ax_ = w_.cwiseProduct(by);
  x_ = bx;
  x_.noalias() += A_->transpose() * ax_;
  auto* z = static_cast<double*>(rhs_->x);
  for (int k = 0; k < n_; ++k) z[k] = x_[order_[at(k)]];
  if (supernodal_) {
    supernodal_factor_.solve(Eigen::Map<Eigen::VectorXd>(z, n_));
  } else {
    solve_simplicial(z);
  }
  for (int k = 0; k < n_; ++k) x[order_[at(k)]] = z[k];
  // y = W(Ax − by).
  ax_.noalias() = *A_ * x;
  y = w_.cwiseProduct(ax_ - by);
}

void NormalEquations::solve_simplicial(double* z) const {
  // L Lᵀ z = rhs in N's order, by the two triangular solves on CHOLMOD's
  // simplicial factor (column j: rows i[p[j] .. p[j]+nz[j]), the diagonal
  // first): cholmod_solve2 would allocate its workspace on every call.
  const auto* lp = static_cast<const int*>(factor_->p);
  const auto* li = static_cast<const int*>(factor_->i);
  const auto* lnz = static_cast<const int*>(factor_->nz);
  const auto* lx = static_cast<const double*>(factor_->x);
  for (int j = 0; j < n_; ++j) {
    const int begin = lp[j], end = lp[j] + lnz[j];
    const double zj = z[j] /= lx[begin];
    for (int q = begin + 1; q < end; ++q) z[li[q]] -= lx[q] * zj;
  }
  for (int j = n_ - 1; j >= 0; --j) {
    const int begin = lp[j], end = lp[j] + lnz[j];
    double zj = z[j];
    for (int q = begin + 1; q < end; ++q) zj -= lx[q] * z[li[q]];
    z[j] = zj / lx[begin];
  }
}

}  // namespace oba::qp
