// CHOLMOD's view of a symmetric matrix stored by its upper triangle in
// compressed columns (int indices, sorted rows): no copy, the arrays stay
// the caller's. Values null: a pattern only.
#pragma once

#include <cholmod.h>

#include <cstddef>

#include "oba/qp/problem.h"

namespace oba::qp {

inline cholmod_sparse upper_triangle_view(int n, int* outer, int* inner, double* values = nullptr) {
  cholmod_sparse s{};
  s.nrow = s.ncol = static_cast<std::size_t>(n);
  s.nzmax = static_cast<std::size_t>(outer[n]);
  s.p = outer;
  s.i = inner;
  s.x = values;
  s.stype = 1;
  s.itype = CHOLMOD_INT;
  s.xtype = values != nullptr ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

// The same of an Eigen matrix's upper triangle (compressed first).
inline cholmod_sparse upper_triangle_view(EigenSparse& m) {
  m.makeCompressed();
  return upper_triangle_view(static_cast<int>(m.rows()), m.outerIndexPtr(), m.innerIndexPtr(), m.valuePtr());
}

}  // namespace oba::qp
