// NumPy arrays of per-body vectors, to and from the world's Eigen types.
#pragma once

#include <pybind11/numpy.h>

#include <cmath>
#include <cstddef>
#include <string>

#include "oba/geometry/types.h"

namespace oba::python {

namespace py = pybind11;

// A new (rows, cols) float64 array whose row i is fill(i, row pointer).
template <typename Fill>
py::array_t<double> make_rows(size_t rows, size_t cols, Fill fill) {
  py::array_t<double> a({rows, cols});
  auto view = a.mutable_unchecked<2>();
  for (size_t i = 0; i < rows; ++i) fill(i, &view(static_cast<py::ssize_t>(i), 0));
  return a;
}

// The array `a` as (rows, cols) float64, every value finite; otherwise a
// ValueError naming `what`.
inline py::array_t<double, py::array::c_style | py::array::forcecast> checked_rows(const py::handle& a, size_t rows,
                                                                                   size_t cols,
                                                                                   const std::string& what) {
  auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!arr) throw py::value_error(what + ": expected an array of numbers");
  if (arr.ndim() != 2 || static_cast<size_t>(arr.shape(0)) != rows || static_cast<size_t>(arr.shape(1)) != cols) {
    throw py::value_error(what + ": expected shape (" + std::to_string(rows) + ", " + std::to_string(cols) + ")");
  }
  const double* d = arr.data();
  for (size_t k = 0; k < rows * cols; ++k) {
    if (!std::isfinite(d[k])) {
      throw py::value_error(what + ": row " + std::to_string(k / cols) + " is not finite");
    }
  }
  return arr;
}

inline Vec3 row_vec3(const double* r) { return Vec3(r[0], r[1], r[2]); }
inline void put_row(const Vec3& v, double* r) {
  for (int k = 0; k < 3; ++k) r[k] = v[k];
}

}  // namespace oba::python
