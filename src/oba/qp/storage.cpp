#include "oba/qp/storage.h"

#include <algorithm>

namespace oba::qp {

namespace {

// Grows `array` to at least `n` entries, never shrinking it (a shrink and
// a regrowth would write the entries in between again). It grows to
// exactly n, as the Eigen buffer of a Vector does, rather than by
// std::vector's doubling: the arrays are as large as the largest QP's.
template <typename T>
T* grown(std::vector<T>& array, Eigen::Index n) {
  const auto size = static_cast<std::size_t>(n);
  if (array.size() < size) {
    array.reserve(size);
    array.resize(size);
  }
  return array.data();
}

}  // namespace

void SparseMatrix::seat(Eigen::Index rows, Eigen::Index cols, Eigen::Index nonzeros) {
  int* outer = outer_.empty() ? &no_columns_ : outer_.data();
  new (static_cast<Base*>(this)) Base(rows, cols, nonzeros, outer, inner_.data(), values_.data());
}

void SparseMatrix::reset(Eigen::Index rows, Eigen::Index cols, Eigen::Index capacity) {
  grown(outer_, cols + 1);
  grown(inner_, capacity);
  grown(values_, capacity);
  std::fill_n(outer_.begin(), cols + 1, 0);
  seat(rows, cols, 0);
}

void SparseMatrix::finish() { seat(rows(), cols(), outerIndexPtr()[cols()]); }

SparseMatrix& SparseMatrix::assign(Eigen::Index rows, Eigen::Index cols, Eigen::Index nonzeros, const int* outer,
                                   const int* inner, const double* values) {
  // Every source is compressed from its first entry on (a SparseMatrix,
  // or an EigenSparse made compressed by operator=).
  std::copy_n(outer, cols + 1, grown(outer_, cols + 1));
  std::copy_n(inner, nonzeros, grown(inner_, nonzeros));
  std::copy_n(values, nonzeros, grown(values_, nonzeros));
  seat(rows, cols, nonzeros);
  return *this;
}

SparseMatrix& SparseMatrix::operator=(const SparseMatrix& other) {
  if (this == &other) return *this;
  return assign(other.rows(), other.cols(), other.nonZeros(), other.outerIndexPtr(), other.innerIndexPtr(),
                other.valuePtr());
}

void SparseMatrix::swap(SparseMatrix& other) noexcept {
  const Eigen::Index rows = this->rows(), cols = this->cols(), nonzeros = nonZeros();
  const Eigen::Index other_rows = other.rows(), other_cols = other.cols(), other_nonzeros = other.nonZeros();
  outer_.swap(other.outer_);
  inner_.swap(other.inner_);
  values_.swap(other.values_);
  seat(other_rows, other_cols, other_nonzeros);
  other.seat(rows, cols, nonzeros);
}

Eigen::VectorBlock<Eigen::VectorXd> grown_head(Eigen::VectorXd& buffer, Eigen::Index n) {
  if (buffer.size() < n) buffer.resize(n);
  return buffer.head(n);
}

void carve(Eigen::VectorXd& buffer, std::initializer_list<std::pair<VectorView*, Eigen::Index>> views) {
  constexpr Eigen::Index kLine = 8;  // doubles per 64-byte line, Eigen's widest alignment
  auto padded = [](Eigen::Index n) { return (n + kLine - 1) / kLine * kLine; };
  Eigen::Index total = 0;
  for (const auto& [view, size] : views) total += padded(size);
  grown_head(buffer, total);
  double* next = buffer.data();
  for (const auto& [view, size] : views) {
    new (view) VectorView(next, size);  // Eigen's way of pointing a Map elsewhere
    next += padded(size);
  }
}

}  // namespace oba::qp
