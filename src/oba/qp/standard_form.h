// The interior-point solver's own view of a Problem: scaled, with every bound
// on a single variable expressed as a variable bound, so that the KKT matrix
// only carries the rows that couple variables.
//
// From a Problem (l ≤ Ax ≤ u, xl ≤ x ≤ xu) it builds
//
//   minimise ½ x̄ᵀP̄x̄ + q̄ᵀx̄   subject to   lo ≤ v ≤ hi,   v = [x̄; Āx̄]  (n + m entries)
//
// * rows with one nonzero become bounds of their variable (the Maros-Meszaros
//   files carry all variable bounds this way, doubling m otherwise);
// * rows with no bound at all (and empty rows) are dropped;
// * a variable whose bounds meet (xl = xu) becomes an equality row, because an
//   interior point cannot live strictly inside a point;
// * Ruiz equilibration (Ruiz 2001, as in OSQP) scales variables by D and rows
//   by E so that the columns of [P Aᵀ; A 0] have unit ∞-norm, and the cost by c:
//   P̄ = cDPD, q̄ = cDq, Ā = EAD, x = Dx̄.
//
// recover() maps a solution back, including the duals of the rows that were
// turned into bounds.
#pragma once

#include "oba/qp/problem.h"
#include "oba/qp/storage.h"

#include <vector>

namespace oba::qp {

struct StandardForm {
  int n = 0;  ///< variables
  int m = 0;  ///< working rows
  SparseMatrix P;  ///< scaled, upper triangle
  SparseMatrix A;  ///< scaled working rows
  // The vectors are views of the present problem's size into storage,
  // which grows to the largest problem met (carve, storage.h).
  VectorView q{nullptr, 0};
  VectorView lo{nullptr, 0}, hi{nullptr, 0};  ///< n + m bounds of v; lo == hi only on rows (equalities)
  VectorView d{nullptr, 0}, e{nullptr, 0};    ///< variable and row scaling
  double c = 1.0;                             ///< cost scaling

  /// Working row -> original row, or −(j+1) for the equality row of fixed variable j.
  std::vector<int> row_source;
  /// The original row that gave variable j its lower (upper) bound, −1 for its own bound,
  /// and that row's coefficient on j.
  std::vector<int> lo_source, hi_source;
  std::vector<double> lo_coefficient, hi_coefficient;
  /// Set when the bounds alone are contradictory (an empty row with 0 ∉ [l, u],
  /// or singleton rows whose bounds cross): the problem is primal infeasible.
  bool trivially_infeasible = false;

  // build_standard_form's storage: the vectors above, the tightened
  // variable bounds and the Ruiz norms (views too), and per original row its
  // nonzeros, the last of them and its working row.
  Eigen::VectorXd storage, bound_storage;
  VectorView xl{nullptr, 0}, xu{nullptr, 0}, col_norm{nullptr, 0}, row_norm{nullptr, 0};
  std::vector<int> count, last_col, new_row;
  std::vector<double> last_value;
};

/// Builds `out` from `problem` (reusing out's storage).
void build_standard_form(const Problem& problem, StandardForm& out);

/// Maps a solution of the standard form (x̄, and ŷ: one dual per entry of v)
/// to the original problem's x, y (rows) and z (bounds).
void recover(const StandardForm& form, const Problem& problem, Eigen::Ref<const Eigen::VectorXd> x_bar,
             Eigen::Ref<const Eigen::VectorXd> y_hat, Vector& x, Vector& y, Vector& z);

}  // namespace oba::qp
