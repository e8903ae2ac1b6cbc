#include "oba/qp/problem.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace oba::qp {

double Problem::objective(Eigen::Ref<const Eigen::VectorXd> x) const {
  return 0.5 * x.dot(P.selfadjointView<Eigen::Upper>() * x) + q.dot(x) + r;
}

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("invalid QP: " + what); }

void check_bounds(const Vector& lo, const Vector& hi, const char* kind) {
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (std::isnan(lo[i]) || std::isnan(hi[i]) || lo[i] == kInfinity || hi[i] == -kInfinity ||
        lo[i] > hi[i]) {
      std::ostringstream s;
      s << kind << " " << i << " has bounds [" << lo[i] << ", " << hi[i] << "]";
      fail(s.str());
    }
  }
}

}  // namespace

void validate(const Problem& p) {
  const Eigen::Index n = p.q.size();
  const Eigen::Index m = p.l.size();
  if (p.P.rows() != n || p.P.cols() != n) fail("P is not n×n with n = size of q");
  if (p.A.cols() != n || p.A.rows() != m) fail("A is not m×n with m = size of l");
  if (p.u.size() != m || p.xl.size() != n || p.xu.size() != n) fail("bound vector sizes disagree");
  if (!std::isfinite(p.r) || !p.q.allFinite()) fail("q or r is not finite");
  for (int j = 0; j < p.P.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(p.P, j); it; ++it) {
      if (it.row() > j) fail("P(" + std::to_string(it.row()) + "," + std::to_string(j) + ") is below the diagonal; store the upper triangle");
      if (!std::isfinite(it.value())) fail("P has a non-finite entry");
    }
  for (int j = 0; j < p.A.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(p.A, j); it; ++it)
      if (!std::isfinite(it.value())) fail("A(" + std::to_string(it.row()) + "," + std::to_string(j) + ") is not finite");
  check_bounds(p.l, p.u, "row");
  check_bounds(p.xl, p.xu, "variable");
}

}  // namespace oba::qp
