// A convex quadratic program in the form every oba stage produces:
//
//   minimise    ½ xᵀPx + qᵀx + r
//   subject to  l ≤ Ax ≤ u,   xl ≤ x ≤ xu,
//
// with P symmetric positive semidefinite. Infinite bounds (±kInfinity) mean
// "no bound"; a row with l = u is an equality. The stages fill a Problem
// through ProblemBuilder (problem_builder.h); QPS files give one through
// read_qps (qps.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <limits>
#include <string>

namespace oba::qp {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
/// A matrix of the same storage on arrays of the caller's.
using SparseView = Eigen::Map<const SparseMatrix>;

struct Problem {
  std::string name;

  /// n×n, the upper triangle (diagonal included) of the symmetric matrix P;
  /// entries below the diagonal are an error. Storing one triangle is what the
  /// LDLᵀ factorisation and QPS files want, and halves the memory.
  SparseMatrix P;
  Eigen::VectorXd q;  ///< n, linear objective
  double r = 0.0;     ///< objective constant

  SparseMatrix A;      ///< m×n constraint matrix
  Eigen::VectorXd l;   ///< m, row lower bounds (-kInfinity for none)
  Eigen::VectorXd u;   ///< m, row upper bounds (+kInfinity for none)
  Eigen::VectorXd xl;  ///< n, variable lower bounds
  Eigen::VectorXd xu;  ///< n, variable upper bounds

  int num_variables() const { return static_cast<int>(q.size()); }
  int num_constraints() const { return static_cast<int>(l.size()); }

  /// ½ xᵀPx + qᵀx + r.
  double objective(const Eigen::VectorXd& x) const;
};

/// Throws std::invalid_argument, naming the offending entry, when the sizes
/// disagree, P has an entry below its diagonal, a number is NaN, a finite
/// bound is infinite in the wrong direction or a lower bound exceeds its upper
/// bound. Convexity (P ⪰ 0) is not checked: that costs a factorisation.
void validate(const Problem& problem);

}  // namespace oba::qp
