// A convex quadratic program in the form every oba stage produces:
//
//   minimise    ½ xᵀPx + qᵀx + r
//   subject to  l ≤ Ax ≤ u,   xl ≤ x ≤ xu,
//
// with P symmetric positive semidefinite. Infinite bounds (±kInfinity) mean
// "no bound"; a row with l = u is an equality. The stages fill a Problem
// through ProblemBuilder (problem_builder.h); QPS files give one through
// read_qps (qps.h). Its vectors and matrices keep their storage from one
// problem to the next (storage.h): a Problem refilled for QPs of changing
// sizes stops allocating once it has met the largest.
#pragma once

#include "oba/qp/storage.h"

#include <limits>
#include <string>

namespace oba::qp {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Problem {
  std::string name;

  /// n×n, the upper triangle (diagonal included) of the symmetric matrix P;
  /// entries below the diagonal are an error. Storing one triangle is what the
  /// LDLᵀ factorisation and QPS files want, and halves the memory.
  SparseMatrix P;
  Vector q;        ///< n, linear objective
  double r = 0.0;  ///< objective constant

  SparseMatrix A;  ///< m×n constraint matrix
  Vector l;        ///< m, row lower bounds (-kInfinity for none)
  Vector u;        ///< m, row upper bounds (+kInfinity for none)
  Vector xl;       ///< n, variable lower bounds
  Vector xu;       ///< n, variable upper bounds

  int num_variables() const { return static_cast<int>(q.size()); }
  int num_constraints() const { return static_cast<int>(l.size()); }

  /// ½ xᵀPx + qᵀx + r.
  double objective(Eigen::Ref<const Eigen::VectorXd> x) const;
};

/// Throws std::invalid_argument, naming the offending entry, when the sizes
/// disagree, P has an entry below its diagonal, a number is NaN, a finite
/// bound is infinite in the wrong direction or a lower bound exceeds its upper
/// bound. Convexity (P ⪰ 0) is not checked: that costs a factorisation.
void validate(const Problem& problem);

}  // namespace oba::qp
