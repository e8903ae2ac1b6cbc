#include "oba/qp/kkt_system.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <utility>

namespace oba::qp {

namespace {

// Refinement stops at this relative residual, or, once the residual is below
// kSlowAccuracy, at the first step that does not cut it by kStopRatio.
constexpr double kRefinementTolerance = 1e-15;
constexpr double kSlowAccuracy = 1e-14;
constexpr double kStopRatio = 2.0;

bool same_pattern(const SparseMatrix& M, const std::vector<int>& outer, const std::vector<int>& inner) {
  const auto nnz = static_cast<std::size_t>(M.nonZeros());
  return outer.size() == static_cast<std::size_t>(M.outerSize()) + 1 && inner.size() == nnz &&
         std::equal(outer.begin(), outer.end(), M.outerIndexPtr()) &&
         std::equal(inner.begin(), inner.end(), M.innerIndexPtr());
}

void remember_pattern(const SparseMatrix& M, std::vector<int>& outer, std::vector<int>& inner) {
  outer.assign(M.outerIndexPtr(), M.outerIndexPtr() + M.outerSize() + 1);
  inner.assign(M.innerIndexPtr(), M.innerIndexPtr() + M.nonZeros());
}

}  // namespace

bool KktSystem::analysed_for(const SparseMatrix& P, const SparseMatrix& A, LinearSystem form) const {
  return analysed_ && form == form_ && same_pattern(P, p_outer_, p_inner_) && same_pattern(A, a_outer_, a_inner_);
}

void KktSystem::setup(const SparseMatrix& P, const SparseMatrix& A, LinearSystem form) {
  P_ = &P;
  A_ = &A;
  n_ = static_cast<int>(P.cols());
  m_ = static_cast<int>(A.rows());
  const int size = n_ + m_;
  const bool reuse = analysed_for(P, A, form);
  form_ = form;
  if (form == LinearSystem::NormalEquations) {
    if (normal_.setup(P, A, reuse)) ++analyses_;
  } else {
    setup_quasi_definite(P, A, reuse);
  }
  if (!reuse) {
    remember_pattern(P, p_outer_, p_inner_);
    remember_pattern(A, a_outer_, a_inner_);
    analysed_ = true;
  }
  carve(storage_, {{&rhs_, size}, {&sol_, size}, {&residual_, size}, {&correction_, size}, {&permuted_, size},
                   {&product_, size}});
}

void KktSystem::setup_quasi_definite(const SparseMatrix& P, const SparseMatrix& A, bool reuse) {
  const int size = n_ + m_;

  // Rows of A, for the columns of Aᵀ.
  a_rows_.assign(A);
  const SparseView a_rows = a_rows_.view();

  // Unpermuted upper triangle of K, every diagonal entry present. Column j < n
  // holds P's column j; column n+i holds row i of A (a column of Aᵀ).
  const auto entries = static_cast<std::size_t>(P.nonZeros() + A.nonZeros() + size);
  k_outer_.resize(static_cast<std::size_t>(size) + 1);
  k_inner_.resize(entries);
  k_value_.resize(entries);
  int* outer = k_outer_.data();
  int* inner = k_inner_.data();
  double* value = k_value_.data();
  diagonal_index_.resize(static_cast<std::size_t>(size));
  grown_head(base_diagonal_, size).setZero();
  int pos = 0;
  for (int j = 0; j < n_; ++j) {
    outer[j] = pos;
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
      if (it.row() == j) {
        base_diagonal_[j] = it.value();
        continue;
      }
      inner[pos] = static_cast<int>(it.row());
      value[pos++] = it.value();
    }
    diagonal_index_[static_cast<std::size_t>(j)] = pos;
    inner[pos] = j;
    value[pos++] = 0.0;
  }
  for (int i = 0; i < m_; ++i) {
    outer[n_ + i] = pos;
    for (SparseView::InnerIterator it(a_rows, i); it; ++it) {
      inner[pos] = static_cast<int>(it.index());
      value[pos++] = it.value();
    }
    diagonal_index_[static_cast<std::size_t>(n_ + i)] = pos;
    inner[pos] = n_ + i;
    value[pos++] = 0.0;
  }
  outer[size] = pos;

  if (!reuse) {
    // Fill-reducing order of the quasi-definite matrix, applied here once
    // so that factorize() works on a matrix already in order and the index
    // maps stay valid.
    amd_.compute(size, {outer, static_cast<std::size_t>(size) + 1}, {inner, static_cast<std::size_t>(pos)});
    const std::span<const int> order = amd_.order();
    position_.resize(static_cast<std::size_t>(size));
    for (int c = 0; c < size; ++c) position_[static_cast<std::size_t>(order[static_cast<std::size_t>(c)])] = c;
    permute();
    ldlt_.analyse(kkt());
    ++analyses_;
  }
  double* kkt_values = kkt_value_.data();
  for (int q = 0; q < pos; ++q) kkt_values[value_map_[static_cast<std::size_t>(q)]] = value[q];
  diag_position_.resize(static_cast<std::size_t>(size));
  for (int c = 0; c < size; ++c)
    diag_position_[static_cast<std::size_t>(c)] = value_map_[static_cast<std::size_t>(diagonal_index_[static_cast<std::size_t>(c)])];
}

void KktSystem::permute() {
  // Entry (i, j) of the upper triangle goes to (min, max) of their
  // positions; each column of the result holds its entries in the order of
  // the columns j they came from (as Eigen's twistedBy places them, which
  // fixes the factorisation's order of operations).
  const int size = n_ + m_;
  const auto pos = static_cast<std::size_t>(k_outer_[static_cast<std::size_t>(size)]);
  kkt_outer_.assign(static_cast<std::size_t>(size) + 1, 0);
  kkt_inner_.resize(pos);
  kkt_value_.resize(pos);
  value_map_.resize(pos);
  auto target = [&](int q, int j) {
    const int a = position_[static_cast<std::size_t>(k_inner_[static_cast<std::size_t>(q)])];
    const int b = position_[static_cast<std::size_t>(j)];
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  for (int j = 0; j < size; ++j)
    for (int q = k_outer_[static_cast<std::size_t>(j)]; q < k_outer_[static_cast<std::size_t>(j) + 1]; ++q)
      ++kkt_outer_[static_cast<std::size_t>(target(q, j).second) + 1];
  for (int c = 0; c < size; ++c) kkt_outer_[static_cast<std::size_t>(c) + 1] += kkt_outer_[static_cast<std::size_t>(c)];
  column_fill_.assign(kkt_outer_.begin(), kkt_outer_.end() - 1);
  for (int j = 0; j < size; ++j)
    for (int q = k_outer_[static_cast<std::size_t>(j)]; q < k_outer_[static_cast<std::size_t>(j) + 1]; ++q) {
      const auto [row, col] = target(q, j);
      const int slot = column_fill_[static_cast<std::size_t>(col)]++;
      kkt_inner_[static_cast<std::size_t>(slot)] = row;
      value_map_[static_cast<std::size_t>(q)] = slot;
    }
}

SparseView KktSystem::kkt() const {
  const int size = n_ + m_;
  return {size, size, kkt_outer_[static_cast<std::size_t>(size)], kkt_outer_.data(), kkt_inner_.data(),
          kkt_value_.data()};
}

bool KktSystem::factorize(Eigen::Ref<const Eigen::VectorXd> dx, Eigen::Ref<const Eigen::VectorXd> e, double rho,
                          double delta) {
  grown_head(dx_, n_) = dx;
  grown_head(e_, m_) = e;
  if (form_ == LinearSystem::NormalEquations) return normal_.factorize(dx, e, rho, delta);
  double* values = kkt_value_.data();
  for (int j = 0; j < n_; ++j) values[diag_position_[static_cast<std::size_t>(j)]] = base_diagonal_[j] + dx[j] + rho;
  for (int i = 0; i < m_; ++i) values[diag_position_[static_cast<std::size_t>(n_ + i)]] = -(e[i] + delta);
  factored_ = ldlt_.factorize(kkt());
  if (!factored_) return false;
  // Quasi-definite inertia: exactly n positive pivots. Anything else means
  // the factorisation lost the structure to rounding (or P is not PSD).
  const std::vector<double>& d = ldlt_.diagonal();
  int positive = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(ldlt_.size()); ++k) {
    if (!std::isfinite(d[k])) return false;
    positive += d[k] > 0.0;
  }
  return positive == n_;
}

void KktSystem::multiply_unregularised(const VectorView& v, VectorView& out) const {
  out.head(n_).noalias() = P_->selfadjointView<Eigen::Upper>() * v.head(n_);
  out.head(n_) += dx_.head(n_).cwiseProduct(v.head(n_));
  out.head(n_).noalias() += A_->transpose() * v.tail(m_);
  out.tail(m_).noalias() = *A_ * v.head(n_);
  out.tail(m_) -= e_.head(m_).cwiseProduct(v.tail(m_));
}

void KktSystem::solve_regularised() {
  if (form_ == LinearSystem::NormalEquations) {
    normal_.solve(residual_.head(n_), residual_.tail(m_), correction_.head(n_), correction_.tail(m_));
    return;
  }
  // After a failed factorisation the correction stays as it was.
  if (!factored_) return;
  for (int c = 0; c < n_ + m_; ++c) permuted_[position_[static_cast<std::size_t>(c)]] = residual_[c];
  ldlt_.solve(permuted_);
  for (int c = 0; c < n_ + m_; ++c) correction_[c] = permuted_[position_[static_cast<std::size_t>(c)]];
}

double KktSystem::solve(Eigen::Ref<const Eigen::VectorXd> bx, Eigen::Ref<const Eigen::VectorXd> by,
                        Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> y, int max_refinement_steps) {
  rhs_.head(n_) = bx;
  rhs_.tail(m_) = by;
  const double scale = std::max(1.0, rhs_.lpNorm<Eigen::Infinity>());
  sol_.setZero();
  residual_ = rhs_;
  double error = residual_.lpNorm<Eigen::Infinity>() / scale;
  for (int step = 0; step <= max_refinement_steps && error > kRefinementTolerance; ++step) {
    solve_regularised();
    sol_ += correction_;
    multiply_unregularised(sol_, product_);
    residual_ = rhs_ - product_;
    const double next = residual_.lpNorm<Eigen::Infinity>() / scale;
    // Refinement converges linearly; once it stalls, further steps only add
    // noise. Dependent active rows (a face's vertices on a flat part), whose
    // E + δ is nearly all δ, converge at a ratio near 1 from about 1e-13 on:
    // there each step costs a solve for digits that nothing downstream reads.
    if (next >= error && step > 0) {
      error = next;
      break;
    }
    const bool slow = step > 0 && next * kStopRatio > error;
    error = next;
    if (slow && error <= kSlowAccuracy) break;
  }
  x = sol_.head(n_);
  y = sol_.tail(m_);
  return error;
}

}  // namespace oba::qp
