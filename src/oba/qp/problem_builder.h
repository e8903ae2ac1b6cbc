// Assembles a Problem entry by entry, the way the simulation stages see it:
// a variable per unknown, a row per linearised constraint (paper eqs. 11-12,
// 16, 20, 22, 25), terms of the objective (eqs. 5, 6, 23) one body at a time.
//
// All storage (entry lists, the sort buffers, and the Problem's vectors and
// matrices, storage.h) keeps its capacity across clear(), so once a frame
// has been built with the largest size seen, building the next ones does
// not allocate.
#pragma once

#include "oba/qp/problem.h"

#include <vector>

namespace oba::qp {

class ProblemBuilder {
 public:
  /// Forgets every variable, row and entry, keeping the memory.
  void clear();

  /// Adds a variable with bounds [lower, upper] (±kInfinity for none) and
  /// linear cost `cost`; returns its index.
  int add_variable(double lower = -kInfinity, double upper = kInfinity, double cost = 0.0);

  /// Adds a row lower ≤ aᵀx ≤ upper with no coefficients yet; returns its index.
  int add_row(double lower, double upper);

  /// Adds `value` to A(row, col). Repeated entries are summed.
  void add_coefficient(int row, int col, double value);

  /// Adds `value` to P(i,j) and, if i ≠ j, to P(j,i): the objective gains
  /// ½·value·x_i² when i = j and value·x_i·x_j otherwise. Repeated entries are summed.
  void add_quadratic(int i, int j, double value);

  /// Adds `value` to q_j.
  void add_linear(int j, double value);
  /// Adds `value` to the objective constant r.
  void add_constant(double value);

  void set_variable_bounds(int j, double lower, double upper);
  void set_row_bounds(int row, double lower, double upper);

  int num_variables() const { return static_cast<int>(q_.size()); }
  int num_rows() const { return static_cast<int>(l_.size()); }

  /// Writes the problem into `out`, reusing its storage. Throws
  /// std::out_of_range if an entry names a variable or row that does not exist.
  void build(Problem& out);

 private:
  struct Entry {
    int row, col;
    double value;
  };
  // Compressed-column assembly by two stable counting sorts (by row, then by
  // column) and a pass that sums duplicates; O(entries), no comparisons.
  void assemble(const std::vector<Entry>& entries, int rows, int cols, SparseMatrix& out);

  std::vector<double> q_, xl_, xu_, l_, u_;
  double r_ = 0.0;
  std::vector<Entry> a_entries_, p_entries_;
  std::vector<Entry> sorted_;
  std::vector<int> count_;
};

}  // namespace oba::qp
