#include "oba/qp/row_compressed.h"

namespace oba::qp {

void RowCompressed::assign(const SparseMatrix& a) {
  rows_ = static_cast<int>(a.rows());
  cols_ = static_cast<int>(a.cols());
  // Counted by row, then filled column by column.
  outer_.assign(static_cast<std::size_t>(rows_) + 1, 0);
  for (int j = 0; j < cols_; ++j)
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) ++outer_[static_cast<std::size_t>(it.row()) + 1];
  for (int r = 0; r < rows_; ++r) outer_[static_cast<std::size_t>(r) + 1] += outer_[static_cast<std::size_t>(r)];
  fill_.assign(outer_.begin(), outer_.end() - 1);
  inner_.resize(static_cast<std::size_t>(a.nonZeros()));
  value_.resize(static_cast<std::size_t>(a.nonZeros()));
  for (int j = 0; j < cols_; ++j)
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
      const auto slot = static_cast<std::size_t>(fill_[static_cast<std::size_t>(it.row())]++);
      inner_[slot] = j;
      value_[slot] = it.value();
    }
}

SparseView RowCompressed::view() const {
  return {cols_, rows_, outer_[static_cast<std::size_t>(rows_)], outer_.data(), inner_.data(), value_.data()};
}

}  // namespace oba::qp
