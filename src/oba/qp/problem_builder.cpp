#include "oba/qp/problem_builder.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace oba::qp {

void ProblemBuilder::clear() {
  q_.clear();
  xl_.clear();
  xu_.clear();
  l_.clear();
  u_.clear();
  r_ = 0.0;
  a_entries_.clear();
  p_entries_.clear();
}

int ProblemBuilder::add_variable(double lower, double upper, double cost) {
  q_.push_back(cost);
  xl_.push_back(lower);
  xu_.push_back(upper);
  return static_cast<int>(q_.size()) - 1;
}

int ProblemBuilder::add_row(double lower, double upper) {
  l_.push_back(lower);
  u_.push_back(upper);
  return static_cast<int>(l_.size()) - 1;
}

void ProblemBuilder::add_coefficient(int row, int col, double value) { a_entries_.push_back({row, col, value}); }

void ProblemBuilder::add_quadratic(int i, int j, double value) {
  // Keep the upper triangle: row index ≤ column index.
  p_entries_.push_back({std::min(i, j), std::max(i, j), value});
}

void ProblemBuilder::add_linear(int j, double value) { q_.at(static_cast<std::size_t>(j)) += value; }

void ProblemBuilder::add_constant(double value) { r_ += value; }

void ProblemBuilder::set_variable_bounds(int j, double lower, double upper) {
  xl_.at(static_cast<std::size_t>(j)) = lower;
  xu_.at(static_cast<std::size_t>(j)) = upper;
}

void ProblemBuilder::set_row_bounds(int row, double lower, double upper) {
  l_.at(static_cast<std::size_t>(row)) = lower;
  u_.at(static_cast<std::size_t>(row)) = upper;
}

void ProblemBuilder::assemble(const std::vector<Entry>& entries, int rows, int cols, SparseMatrix& out) {
  for (const Entry& e : entries)
    if (e.row < 0 || e.row >= rows || e.col < 0 || e.col >= cols)
      throw std::out_of_range("ProblemBuilder: entry (" + std::to_string(e.row) + "," + std::to_string(e.col) +
                              ") outside a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix");
  const std::size_t nnz = entries.size();
  sorted_.resize(nnz);
  // Pass 1: stable counting sort by row into sorted_.
  count_.assign(static_cast<std::size_t>(std::max(rows, cols)) + 1, 0);
  for (const Entry& e : entries) ++count_[static_cast<std::size_t>(e.row) + 1];
  for (int i = 0; i < rows; ++i) count_[static_cast<std::size_t>(i) + 1] += count_[static_cast<std::size_t>(i)];
  for (const Entry& e : entries) sorted_[static_cast<std::size_t>(count_[static_cast<std::size_t>(e.row)]++)] = e;

  // Pass 2: stable counting sort by column, straight into the CSC arrays; rows
  // stay increasing inside each column because pass 1 ordered them.
  out.reset(rows, cols, static_cast<Eigen::Index>(nnz));  // column starts all 0
  int* outer = out.outerIndexPtr();
  int* inner = out.innerIndexPtr();
  double* value = out.valuePtr();
  for (const Entry& e : sorted_) ++outer[e.col + 1];
  for (int j = 0; j < cols; ++j) outer[j + 1] += outer[j];
  count_.assign(outer, outer + cols);
  for (const Entry& e : sorted_) {
    const int k = count_[static_cast<std::size_t>(e.col)]++;
    inner[k] = e.row;
    value[k] = e.value;
  }

  // Pass 3: sum duplicates in place, compacting the arrays.
  int write = 0;
  int start = 0;
  for (int j = 0; j < cols; ++j) {
    const int end = outer[j + 1];
    const int column_start = write;
    for (int k = start; k < end; ++k) {
      if (write > column_start && inner[write - 1] == inner[k]) {
        value[write - 1] += value[k];
      } else {
        inner[write] = inner[k];
        value[write] = value[k];
        ++write;
      }
    }
    outer[j] = column_start;
    start = end;
  }
  outer[cols] = write;
  out.finish();
}

void ProblemBuilder::build(Problem& out) {
  const int n = num_variables();
  const int m = num_rows();
  out.q = Eigen::Map<const Eigen::VectorXd>(q_.data(), n);
  out.xl = Eigen::Map<const Eigen::VectorXd>(xl_.data(), n);
  out.xu = Eigen::Map<const Eigen::VectorXd>(xu_.data(), n);
  out.l = Eigen::Map<const Eigen::VectorXd>(l_.data(), m);
  out.u = Eigen::Map<const Eigen::VectorXd>(u_.data(), m);
  out.r = r_;
  assemble(a_entries_, m, n, out.A);
  assemble(p_entries_, n, n, out.P);
}

}  // namespace oba::qp
