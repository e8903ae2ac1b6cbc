#include "oba/qp/standard_form.h"

#include <algorithm>
#include <cmath>

namespace oba::qp {

namespace {

constexpr int kRuizIterations = 15;
// Bounds on a single Ruiz step, as in OSQP: a row or column of zeros (or of
// huge numbers) must not blow the scaling up.
constexpr double kMinNorm = 1e-4;
constexpr double kMaxNorm = 1e4;

double step_for(double norm) {
  if (norm == 0.0) return 1.0;
  return 1.0 / std::sqrt(std::clamp(norm, kMinNorm, kMaxNorm));
}

// Infinity norms of the columns of the symmetric matrix stored as `upper`
// and of `a` (if given), and of the rows of `a`.
void norms(const SparseMatrix& upper, const SparseMatrix* a, VectorView& col, VectorView& row) {
  col.setZero();
  row.setZero();
  for (int j = 0; j < upper.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(upper, j); it; ++it) {
      const double v = std::abs(it.value());
      col[j] = std::max(col[j], v);
      col[it.row()] = std::max(col[it.row()], v);
    }
  if (a == nullptr) return;
  for (int j = 0; j < a->outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(*a, j); it; ++it) {
      const double v = std::abs(it.value());
      col[j] = std::max(col[j], v);
      row[it.row()] = std::max(row[it.row()], v);
    }
}

// Tightens [lo, hi] of a variable with a bound coming from `source` (a row, or −1).
void tighten_lower(double bound, int source, double coefficient, double& lo, int& lo_source, double& lo_coef) {
  if (bound > lo) {
    lo = bound;
    lo_source = source;
    lo_coef = coefficient;
  }
}
void tighten_upper(double bound, int source, double coefficient, double& hi, int& hi_source, double& hi_coef) {
  if (bound < hi) {
    hi = bound;
    hi_source = source;
    hi_coef = coefficient;
  }
}

}  // namespace

void build_standard_form(const Problem& p, StandardForm& f) {
  const int n = p.num_variables();
  const int m_original = p.num_constraints();
  f.n = n;
  f.trivially_infeasible = false;

  // Nonzeros per row, and the (column, value) of the last one seen.
  std::vector<int>& count = f.count;
  std::vector<int>& last_col = f.last_col;
  std::vector<double>& last_value = f.last_value;
  count.assign(static_cast<std::size_t>(m_original), 0);
  last_col.assign(static_cast<std::size_t>(m_original), -1);
  last_value.assign(static_cast<std::size_t>(m_original), 0.0);
  for (int j = 0; j < p.A.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(p.A, j); it; ++it) {
      if (it.value() == 0.0) continue;
      const auto i = static_cast<std::size_t>(it.row());
      ++count[i];
      last_col[i] = j;
      last_value[i] = it.value();
    }

  // Variable bounds, tightened by singleton rows. The vectors of n entries
  // are placed now; those of m (the working rows) once m is known.
  carve(f.bound_storage, {{&f.xl, n}, {&f.xu, n}});
  VectorView& xl = f.xl;
  VectorView& xu = f.xu;
  xl = p.xl;
  xu = p.xu;
  f.lo_source.assign(static_cast<std::size_t>(n), -1);
  f.hi_source.assign(static_cast<std::size_t>(n), -1);
  f.lo_coefficient.assign(static_cast<std::size_t>(n), 1.0);
  f.hi_coefficient.assign(static_cast<std::size_t>(n), 1.0);
  std::vector<int>& new_row = f.new_row;
  new_row.assign(static_cast<std::size_t>(m_original), -1);
  f.row_source.clear();
  for (int i = 0; i < m_original; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const bool free_row = std::isinf(p.l[i]) && std::isinf(p.u[i]);
    if (free_row) continue;
    if (count[ui] == 0) {
      if (p.l[i] > 0.0 || p.u[i] < 0.0) f.trivially_infeasible = true;
      continue;
    }
    if (count[ui] == 1) {
      const int j = last_col[ui];
      const auto uj = static_cast<std::size_t>(j);
      const double a = last_value[ui];
      const double from_l = p.l[i] / a, from_u = p.u[i] / a;  // ±∞ / a keeps its meaning
      if (a > 0) {
        tighten_lower(from_l, i, a, xl[j], f.lo_source[uj], f.lo_coefficient[uj]);
        tighten_upper(from_u, i, a, xu[j], f.hi_source[uj], f.hi_coefficient[uj]);
      } else {
        tighten_lower(from_u, i, a, xl[j], f.lo_source[uj], f.lo_coefficient[uj]);
        tighten_upper(from_l, i, a, xu[j], f.hi_source[uj], f.hi_coefficient[uj]);
      }
      continue;
    }
    new_row[ui] = static_cast<int>(f.row_source.size());
    f.row_source.push_back(i);
  }
  const int kept = static_cast<int>(f.row_source.size());
  for (int j = 0; j < n; ++j) {
    if (xl[j] > xu[j]) f.trivially_infeasible = true;
    if (xl[j] == xu[j]) f.row_source.push_back(-(j + 1));
  }
  const int m = static_cast<int>(f.row_source.size());
  f.m = m;

  // Working A: the kept rows in their order, then one row per fixed variable.
  SparseMatrix& a = f.A;
  a.reset(m, n, p.A.nonZeros() + (m - kept));
  {
    int* outer = a.outerIndexPtr();
    int* inner = a.innerIndexPtr();
    double* value = a.valuePtr();
    int pos = 0;
    int fixed_row = kept;
    for (int j = 0; j < n; ++j) {
      outer[j] = pos;
      for (SparseMatrix::InnerIterator it(p.A, j); it; ++it) {
        const int r = new_row[static_cast<std::size_t>(it.row())];
        if (r < 0 || it.value() == 0.0) continue;
        inner[pos] = r;
        value[pos++] = it.value();
      }
      if (xl[j] == xu[j]) {
        inner[pos] = fixed_row++;
        value[pos++] = 1.0;
      }
    }
    outer[n] = pos;
    a.finish();
  }
  f.P = p.P;

  // Ruiz equilibration of [P Aᵀ; A 0].
  carve(f.storage, {{&f.q, n}, {&f.lo, n + m}, {&f.hi, n + m}, {&f.d, n}, {&f.e, m}, {&f.col_norm, n}, {&f.row_norm, m}});
  VectorView& col = f.col_norm;
  VectorView& row = f.row_norm;
  f.d.setOnes();
  f.e.setOnes();
  for (int k = 0; k < kRuizIterations; ++k) {
    norms(f.P, &a, col, row);
    for (int j = 0; j < n; ++j) col[j] = step_for(col[j]);
    for (int i = 0; i < m; ++i) row[i] = step_for(row[i]);
    for (int j = 0; j < n; ++j)
      for (SparseMatrix::InnerIterator it(f.P, j); it; ++it) it.valueRef() *= col[it.row()] * col[j];
    for (int j = 0; j < n; ++j)
      for (SparseMatrix::InnerIterator it(a, j); it; ++it) it.valueRef() *= row[it.row()] * col[j];
    f.d.array() *= col.array();
    f.e.array() *= row.array();
  }
  // Cost scaling: the objective's gradient of order one.
  norms(f.P, nullptr, col, row);
  f.q = f.d.cwiseProduct(p.q);
  const double mean_p = n > 0 ? col.mean() : 0.0;
  const double q_norm = n > 0 ? f.q.lpNorm<Eigen::Infinity>() : 0.0;
  const double cost = std::max(mean_p, q_norm);
  f.c = cost == 0.0 ? 1.0 : 1.0 / std::clamp(cost, kMinNorm, kMaxNorm);
  f.P *= f.c;
  f.q *= f.c;

  // Bounds of v = [x̄; Āx̄].
  for (int j = 0; j < n; ++j) {
    if (xl[j] == xu[j]) {  // held by its equality row instead
      f.lo[j] = -kInfinity;
      f.hi[j] = kInfinity;
    } else {
      f.lo[j] = xl[j] / f.d[j];
      f.hi[j] = xu[j] / f.d[j];
    }
  }
  for (int r = 0; r < m; ++r) {
    const int source = f.row_source[static_cast<std::size_t>(r)];
    if (source >= 0) {
      f.lo[n + r] = p.l[source] * f.e[r];
      f.hi[n + r] = p.u[source] * f.e[r];
    } else {
      const int j = -source - 1;
      f.lo[n + r] = f.hi[n + r] = xl[j] * f.e[r];
    }
  }
}

void recover(const StandardForm& f, const Problem& p, Eigen::Ref<const Eigen::VectorXd> x_bar,
             Eigen::Ref<const Eigen::VectorXd> y_hat,
             Vector& x, Vector& y, Vector& z) {
  const int n = f.n;
  x = f.d.cwiseProduct(x_bar);
  y.setZero(p.num_constraints());
  // ζ_j: the dual of variable j's effective bounds, in original units, held
  // in z until it is handed out (no vector of its own to allocate).
  z.resize(n);
  for (int j = 0; j < n; ++j) z[j] = y_hat[j] / (f.c * f.d[j]);
  for (int r = 0; r < f.m; ++r) {
    const int source = f.row_source[static_cast<std::size_t>(r)];
    const double dual = y_hat[n + r] * f.e[r] / f.c;
    if (source >= 0) y[source] = dual;
    else z[-source - 1] += dual;
  }
  // Hand each side's share to the row or bound it came from.
  for (int j = 0; j < n; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    const double zeta = z[j];
    z[j] = 0.0;
    const double lower_part = std::max(zeta, 0.0), upper_part = std::min(zeta, 0.0);
    if (f.lo_source[uj] < 0) z[j] += lower_part;
    else y[f.lo_source[uj]] += lower_part / f.lo_coefficient[uj];
    if (f.hi_source[uj] < 0) z[j] += upper_part;
    else y[f.hi_source[uj]] += upper_part / f.hi_coefficient[uj];
  }
}

}  // namespace oba::qp
