#include "oba/qp/kkt_system.h"

#include <Eigen/OrderingMethods>

#include <algorithm>
#include <cmath>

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
  rhs_.resize(size);
  sol_.resize(size);
  residual_.resize(size);
  correction_.resize(size);
  permuted_.resize(size);
  product_.resize(size);
}

void KktSystem::setup_quasi_definite(const SparseMatrix& P, const SparseMatrix& A, bool reuse) {
  const int size = n_ + m_;

  // Rows of A (A's transpose, compressed by row), for the columns of Aᵀ.
  row_outer_.assign(static_cast<std::size_t>(m_) + 1, 0);
  for (int j = 0; j < n_; ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) ++row_outer_[static_cast<std::size_t>(it.row()) + 1];
  for (int i = 0; i < m_; ++i) row_outer_[static_cast<std::size_t>(i) + 1] += row_outer_[static_cast<std::size_t>(i)];
  row_fill_.assign(row_outer_.begin(), row_outer_.end() - 1);
  row_col_.resize(static_cast<std::size_t>(A.nonZeros()));
  row_value_.resize(static_cast<std::size_t>(A.nonZeros()));
  for (int j = 0; j < n_; ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      const auto slot = static_cast<std::size_t>(row_fill_[static_cast<std::size_t>(it.row())]++);
      row_col_[slot] = j;
      row_value_[slot] = it.value();
    }

  // Unpermuted upper triangle of K, every diagonal entry present. Column j < n
  // holds P's column j; column n+i holds row i of A (a column of Aᵀ).
  SparseMatrix& k = unpermuted_;
  k.resize(size, size);  // keeps its storage when the size is the same
  k.resizeNonZeros(P.nonZeros() + A.nonZeros() + size);
  int* outer = k.outerIndexPtr();
  int* inner = k.innerIndexPtr();
  double* value = k.valuePtr();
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
    for (int q = row_outer_[static_cast<std::size_t>(i)]; q < row_outer_[static_cast<std::size_t>(i) + 1]; ++q) {
      inner[pos] = row_col_[static_cast<std::size_t>(q)];
      value[pos++] = row_value_[static_cast<std::size_t>(q)];
    }
    diagonal_index_[static_cast<std::size_t>(n_ + i)] = pos;
    inner[pos] = n_ + i;
    value[pos++] = 0.0;
  }
  outer[size] = pos;
  k.resizeNonZeros(pos);

  if (!reuse) {
    // Fill-reducing order of the quasi-definite matrix, as SimplicialLDLT
    // would choose it, but applied here once so that factorize() works on a
    // matrix already in order and the index maps stay valid.
    Eigen::AMDOrdering<int> amd;
    amd(k.selfadjointView<Eigen::Upper>(), perm_inverse_);
    perm_ = perm_inverse_.inverse();
    // Label each entry with its index, permute, and read the labels back.
    SparseMatrix labels = k;
    for (int q = 0; q < pos; ++q) labels.valuePtr()[q] = q;
    kkt_.resize(size, size);
    kkt_.selfadjointView<Eigen::Upper>() = labels.selfadjointView<Eigen::Upper>().twistedBy(perm_);
    value_map_.assign(static_cast<std::size_t>(pos), 0);
    for (int q = 0; q < kkt_.nonZeros(); ++q)
      value_map_[static_cast<std::size_t>(std::lround(kkt_.valuePtr()[q]))] = q;
    ldlt_.analyzePattern(kkt_);
    ++analyses_;
  }
  double* kkt_values = kkt_.valuePtr();
  for (int q = 0; q < pos; ++q) kkt_values[value_map_[static_cast<std::size_t>(q)]] = value[q];
  diag_position_.resize(static_cast<std::size_t>(size));
  for (int c = 0; c < size; ++c)
    diag_position_[static_cast<std::size_t>(c)] = value_map_[static_cast<std::size_t>(diagonal_index_[static_cast<std::size_t>(c)])];
}

bool KktSystem::factorize(Eigen::Ref<const Eigen::VectorXd> dx, Eigen::Ref<const Eigen::VectorXd> e, double rho,
                          double delta) {
  grown_head(dx_, n_) = dx;
  grown_head(e_, m_) = e;
  if (form_ == LinearSystem::NormalEquations) return normal_.factorize(dx, e, rho, delta);
  double* values = kkt_.valuePtr();
  for (int j = 0; j < n_; ++j) values[diag_position_[static_cast<std::size_t>(j)]] = base_diagonal_[j] + dx[j] + rho;
  for (int i = 0; i < m_; ++i) values[diag_position_[static_cast<std::size_t>(n_ + i)]] = -(e[i] + delta);
  ldlt_.factorize_in_order(kkt_);
  if (ldlt_.info() != Eigen::Success) return false;
  // Quasi-definite inertia: exactly n positive pivots. Anything else means
  // the factorisation lost the structure to rounding (or P is not PSD).
  const Eigen::VectorXd& d = ldlt_.vectorD();
  int positive = 0;
  for (Eigen::Index k = 0; k < d.size(); ++k) {
    if (!std::isfinite(d[k])) return false;
    positive += d[k] > 0.0;
  }
  return positive == n_;
}

void KktSystem::multiply_unregularised(const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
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
  permuted_.noalias() = perm_ * residual_;
  correction_ = ldlt_.solve(permuted_);
  permuted_.noalias() = perm_inverse_ * correction_;
  correction_.swap(permuted_);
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
