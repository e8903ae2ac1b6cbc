#include "oba/qp/normal_equations.h"

#include <cholmod.h>

#include "oba/qp/cholmod_view.h"

#include <algorithm>
#include <cmath>
#include <span>

namespace oba::qp {

namespace {

std::size_t at(int k) { return static_cast<std::size_t>(k); }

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
// own default for the same choice (supernodal_switch), counted as CHOLMOD
// counts them (Σ c_j² / Σ c_j over the columns' entries c_j, diagonal
// included). Below it, the supernodes are a few columns wide and the
// simplicial factorisation is as fast (docs/qp.md).
constexpr double kSupernodalSwitch = 40.0;

}  // namespace

NormalEquations::NormalEquations() : common_(new cholmod_common) {
  cholmod_start(common_);
  // CHOLMOD serves the supernodal path's analysis alone; a failure there is
  // SupernodalCholesky's to report (std::bad_alloc), not CHOLMOD's to print.
  common_->print = 0;
  common_->error_handler = nullptr;
}

NormalEquations::~NormalEquations() {
  cholmod_finish(common_);
  delete common_;
}

SparseView NormalEquations::matrix() const {
  return {n_, n_, outer_[at(n_)], outer_.data(), inner_.data(), values_.data()};
}

cholmod_sparse NormalEquations::cholmod_matrix() {
  return upper_triangle_view(n_, outer_.data(), inner_.data(), values_.data());
}

bool NormalEquations::setup(const SparseMatrix& P, const SparseMatrix& A, bool reuse) {
  P_ = &P;
  A_ = &A;
  n_ = static_cast<int>(P.cols());
  m_ = static_cast<int>(A.rows());
  a_rows_.assign(A);
  const bool analysed = !reuse || !analysed_;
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
  carve(storage_, {{&w_, m_}, {&ax_, m_}, {&x_, n_}, {&z_, n_}});
  return analysed;
}

void NormalEquations::analyse(const SparseMatrix& P) {
  const SparseView a_rows = a_rows_.view();  // column r: row r of A
  // The upper triangle of N unpermuted, column by column: the diagonal, P's
  // entries, and c ≤ j for every row r through j and c on r. A marker per
  // row index makes each column's set without sorting the products.
  pattern_outer_.resize(at(n_) + 1);
  pattern_inner_.clear();
  mark_.assign(at(n_), -1);
  pattern_outer_[0] = 0;
  for (int j = 0; j < n_; ++j) {
    const std::size_t begin = pattern_inner_.size();
    auto add = [&](int i) {
      if (mark_[at(i)] == j) return;
      mark_[at(i)] = j;
      pattern_inner_.push_back(i);
    };
    add(j);
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) add(static_cast<int>(it.row()));
    for (SparseMatrix::InnerIterator rj(*A_, j); rj; ++rj)
      for (SparseView::InnerIterator rc(a_rows, static_cast<int>(rj.row())); rc && rc.row() <= j; ++rc)
        add(static_cast<int>(rc.row()));
    std::sort(pattern_inner_.begin() + static_cast<std::ptrdiff_t>(begin), pattern_inner_.end());
    pattern_outer_[at(j) + 1] = static_cast<int>(pattern_inner_.size());
  }
  const int entries = static_cast<int>(pattern_inner_.size());
  const std::vector<int>& outer = pattern_outer_;
  const std::vector<int>& inner = pattern_inner_;

  // Fill-reducing order (AMD) of that pattern.
  amd_.compute(n_, outer, inner);
  const std::span<const int> order = amd_.order();
  position_.resize(at(n_));
  for (int k = 0; k < n_; ++k) position_[at(order[at(k)])] = k;

  // The same entries in that order: entry (i, j) goes to (min, max) of
  // (position i, position j); counted by column, then each column sorted.
  outer_.assign(at(n_) + 1, 0);
  inner_.resize(at(entries));
  values_.resize(at(entries));
  auto permuted = [&](int q, int j) {
    const int a = position_[at(inner[at(q)])], b = position_[at(j)];
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  for (int j = 0; j < n_; ++j)
    for (int q = outer[at(j)]; q < outer[at(j) + 1]; ++q) ++outer_[at(permuted(q, j).second) + 1];
  for (int k = 0; k < n_; ++k) outer_[at(k) + 1] += outer_[at(k)];
  fill_.assign(outer_.begin(), outer_.end() - 1);
  owner_.resize(at(entries));
  for (int j = 0; j < n_; ++j)
    for (int q = outer[at(j)]; q < outer[at(j) + 1]; ++q) {
      const auto [row, col] = permuted(q, j);
      const int slot = fill_[at(col)]++;
      inner_[at(slot)] = row;
      owner_[at(slot)] = q;
    }
  // Sort each column by row, carrying the unpermuted entry along.
  place_.resize(at(entries));
  for (int k = 0; k < n_; ++k) {
    column_.clear();
    for (int s = outer_[at(k)]; s < outer_[at(k) + 1]; ++s) column_.emplace_back(inner_[at(s)], owner_[at(s)]);
    std::sort(column_.begin(), column_.end());
    for (std::size_t t = 0; t < column_.size(); ++t) {
      const int slot = outer_[at(k)] + static_cast<int>(t);
      inner_[at(slot)] = column_[t].first;
      place_[at(column_[t].second)] = slot;
    }
  }

  // Where each contribution goes, in setup()'s order of the products.
  diag_place_.resize(at(n_));
  p_place_.clear();
  product_place_.clear();
  product_row_.clear();
  std::vector<int>& where = mark_;  // where[i]: entry (i, j) of the current column j
  for (int j = 0; j < n_; ++j) {
    for (int q = outer[at(j)]; q < outer[at(j) + 1]; ++q) where[at(inner[at(q)])] = place_[at(q)];
    diag_place_[at(j)] = where[at(j)];
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) p_place_.push_back(where[at(static_cast<int>(it.row()))]);
    for (SparseMatrix::InnerIterator rj(*A_, j); rj; ++rj)
      for (SparseView::InnerIterator rc(a_rows, static_cast<int>(rj.row())); rc && rc.row() <= j; ++rc) {
        product_place_.push_back(where[at(static_cast<int>(rc.row()))]);
        product_row_.push_back(static_cast<int>(rj.row()));
      }
  }
  // The elimination tree and column counts; from them the factor's flops
  // per entry.
  ldlt_.analyse(matrix());
  double entries_of_l = 0.0, flops = 0.0;
  for (int j = 0; j < n_; ++j) {
    const double count = ldlt_.column_entries(j) + 1.0;
    entries_of_l += count;
    flops += count * count;
  }
  supernodal_ = n_ > 0 && flops >= kSupernodalSwitch * entries_of_l;
  if (supernodal_) {
    cholmod_sparse view = cholmod_matrix();
    supernodal_factor_.analyse(&view, common_);
  }
  analysed_ = true;
}

bool NormalEquations::factorize(Eigen::Ref<const Eigen::VectorXd> dx, Eigen::Ref<const Eigen::VectorXd> e, double rho,
                                double delta) {
  rho = std::max(rho, kMinPrimalRegularisation);
  double* values = values_.data();
  std::fill(values, values + outer_[at(n_)], 0.0);
  const double* p_values = P_->valuePtr();
  for (std::size_t q = 0; q < p_place_.size(); ++q) values[p_place_[q]] += p_values[q];
  for (int j = 0; j < n_; ++j) values[diag_place_[at(j)]] += dx[j] + rho;
  for (int r = 0; r < m_; ++r) w_[r] = 1.0 / (e[r] + delta);
  for (std::size_t k = 0; k < product_place_.size(); ++k)
    values[product_place_[k]] += w_[product_row_[k]] * product_[k];
  if (supernodal_) {
    cholmod_sparse view = cholmod_matrix();
    return supernodal_factor_.factorize(&view);
  }
  // N is positive definite: every pivot of its LDLᵀ positive and finite.
  return ldlt_.factorize(matrix(), /*positive_definite=*/true);
}

void NormalEquations::solve(const Eigen::Ref<const Eigen::VectorXd>& bx, const Eigen::Ref<const Eigen::VectorXd>& by,
                            Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> y) {
  // N x = bx + AᵀW by, in N's order.
  ax_ = w_.cwiseProduct(by);
  x_ = bx;
  x_.noalias() += A_->transpose() * ax_;
  const std::span<const int> order = amd_.order();
  for (int k = 0; k < n_; ++k) z_[k] = x_[order[at(k)]];
  if (supernodal_) {
    supernodal_factor_.solve(z_);
  } else {
    ldlt_.solve(z_);
  }
  for (int k = 0; k < n_; ++k) x[order[at(k)]] = z_[k];
  // y = W(Ax − by).
  ax_.noalias() = *A_ * x;
  y = w_.cwiseProduct(ax_ - by);
}

}  // namespace oba::qp
