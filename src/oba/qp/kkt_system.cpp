#include "oba/qp/kkt_system.h"

#include <Eigen/OrderingMethods>

#include <algorithm>
#include <cmath>

namespace oba::qp {

namespace {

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

void KktSystem::setup(const SparseMatrix& P, const SparseMatrix& A, LinearSystem form) {
  P_ = &P;
  A_ = &A;
  n_ = static_cast<int>(P.cols());
  m_ = static_cast<int>(A.rows());
  const int size = n_ + m_;
  const bool reuse = analysed_ && form == form_ && same_pattern(P, p_outer_, p_inner_) &&
                     same_pattern(A, a_outer_, a_inner_);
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

  // Unpermuted upper triangle of K, every diagonal entry present. Column j < n
  // holds P's column j; column n+i holds row i of A (a column of Aᵀ).
  const SparseMatrix at = A.transpose();
  SparseMatrix k(size, size);
  k.resizeNonZeros(P.nonZeros() + A.nonZeros() + size);
  int* outer = k.outerIndexPtr();
  int* inner = k.innerIndexPtr();
  double* value = k.valuePtr();
  std::vector<int> diagonal_index(static_cast<std::size_t>(size));
  base_diagonal_.setZero(size);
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
    diagonal_index[static_cast<std::size_t>(j)] = pos;
    inner[pos] = j;
    value[pos++] = 0.0;
  }
  for (int i = 0; i < m_; ++i) {
    outer[n_ + i] = pos;
    for (SparseMatrix::InnerIterator it(at, i); it; ++it) {
      inner[pos] = static_cast<int>(it.row());
      value[pos++] = it.value();
    }
    diagonal_index[static_cast<std::size_t>(n_ + i)] = pos;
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
    diag_position_[static_cast<std::size_t>(c)] = value_map_[static_cast<std::size_t>(diagonal_index[static_cast<std::size_t>(c)])];
}

bool KktSystem::factorize(const Eigen::VectorXd& dx, const Eigen::VectorXd& e, double rho, double delta) {
  dx_ = dx;
  e_ = e;
  if (form_ == LinearSystem::NormalEquations) return normal_.factorize(dx, e, rho, delta);
  double* values = kkt_.valuePtr();
  for (int j = 0; j < n_; ++j) values[diag_position_[static_cast<std::size_t>(j)]] = base_diagonal_[j] + dx[j] + rho;
  for (int i = 0; i < m_; ++i) values[diag_position_[static_cast<std::size_t>(n_ + i)]] = -(e[i] + delta);
  ldlt_.factorize(kkt_);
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
  out.head(n_) += dx_.cwiseProduct(v.head(n_));
  out.head(n_).noalias() += A_->transpose() * v.tail(m_);
  out.tail(m_).noalias() = *A_ * v.head(n_);
  out.tail(m_) -= e_.cwiseProduct(v.tail(m_));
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

double KktSystem::solve(const Eigen::VectorXd& bx, const Eigen::VectorXd& by, Eigen::VectorXd& x, Eigen::VectorXd& y,
                        int max_refinement_steps) {
  rhs_.head(n_) = bx;
  rhs_.tail(m_) = by;
  const double scale = std::max(1.0, rhs_.lpNorm<Eigen::Infinity>());
  sol_.setZero();
  residual_ = rhs_;
  double error = residual_.lpNorm<Eigen::Infinity>() / scale;
  for (int step = 0; step <= max_refinement_steps && error > 1e-15; ++step) {
    solve_regularised();
    sol_ += correction_;
    multiply_unregularised(sol_, product_);
    residual_ = rhs_ - product_;
    const double next = residual_.lpNorm<Eigen::Infinity>() / scale;
    // Refinement converges linearly; once it stalls, further steps only add noise.
    if (next >= error && step > 0) {
      error = next;
      break;
    }
    error = next;
  }
  x = sol_.head(n_);
  y = sol_.tail(m_);
  return error;
}

}  // namespace oba::qp
