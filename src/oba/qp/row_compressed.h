// A column-compressed matrix A transposed, Aᵀ, on arrays that only grow:
// column r of the view is row r of A, its entries in increasing column
// order (as Eigen's transposition leaves them). The KKT system and the
// normal equations read A by rows; an Eigen transposition would allocate a
// new matrix for every QP.
#pragma once

#include "oba/qp/problem.h"

#include <vector>

namespace oba::qp {

class RowCompressed {
 public:
  /// Aᵀ of `a` (the arrays keep their storage while a's size holds).
  void assign(const SparseMatrix& a);
  /// The last assign's Aᵀ (cols(a) × rows(a)).
  SparseView view() const;

 private:
  int rows_ = 0, cols_ = 0;  // of A
  std::vector<int> outer_, fill_, inner_;
  std::vector<double> value_;
};

}  // namespace oba::qp
