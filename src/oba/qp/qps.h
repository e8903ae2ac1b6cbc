// QPS files: free-format MPS with a quadratic objective section, so that any QP
// a stage builds can be dumped and replayed (`oba qp solve`), and the
// Maros-Meszaros set can be read.
//
// Conventions (those of CPLEX, Clp's CoinMpsIO and the Maros-Meszaros files,
// see shared/qp/maros-meszaros/README.md):
// * the first N row is the objective; further N rows are kept as free rows
//   (−∞ ≤ aᵀx ≤ +∞) so that row numbering matches the file;
// * RHS on the objective row is −r (objective = ½xᵀPx + qᵀx − RHS);
// * RANGES follow the MPS rules (E rows: the sign of R picks the side);
// * default bounds are [0, +∞); UP with a negative value on a variable whose
//   lower bound was not given makes the lower bound −∞ (the classic rule);
// * QUADOBJ (and QSECTION) hold one triangle of P, each off-diagonal entry
//   standing for both P_ij and P_ji; QMATRIX holds the full matrix, of which
//   the upper triangle is kept;
// * integer markers and integer bound types are read as continuous.
#pragma once

#include "oba/qp/problem.h"

#include <iosfwd>
#include <stdexcept>
#include <string>

namespace oba::qp {

/// A malformed QPS file; what() reads "FILE:LINE: message".
class QpsError : public std::runtime_error {
 public:
  QpsError(const std::string& source, int line, const std::string& message);
  int line() const { return line_; }

 private:
  int line_;
};

/// Reads a problem; `source` names the stream in error messages. Throws QpsError.
Problem read_qps(std::istream& in, const std::string& source = "<stream>");
/// Reads a file; throws QpsError (line 0 when it cannot be opened).
Problem read_qps_file(const std::string& path);

/// Writes `problem` in free MPS: rows R0000…, columns C0000…, objective row
/// OBJ, numbers in the shortest form that reads back to the same double, so
/// that read_qps(write_qps(p)) == p exactly.
void write_qps(std::ostream& out, const Problem& problem);
void write_qps_file(const std::string& path, const Problem& problem);

}  // namespace oba::qp
