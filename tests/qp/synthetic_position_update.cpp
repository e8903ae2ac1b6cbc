#include "synthetic_position_update.h"

#include "oba/qp/problem_builder.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace oba::qp::testing {

namespace {

// Uniform in [lo, hi) from raw 64-bit draws, identical on every standard library
// (std::uniform_real_distribution is not specified bit for bit).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  int index(int count) { return static_cast<int>(uniform(0.0, count)); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace

SyntheticProblem make_position_update_qp(const SyntheticOptions& o) {
  Random random(o.seed);
  // Bodies on a cubic grid, spacing D (touching).
  const int side = std::max(1, static_cast<int>(std::ceil(std::cbrt(o.bodies))));
  std::vector<Eigen::Vector3d> centre(static_cast<std::size_t>(o.bodies));
  for (int i = 0; i < o.bodies; ++i)
    centre[static_cast<std::size_t>(i)] =
        o.diameter * Eigen::Vector3d(i % side, (i / side) % side, i / (side * side));
  // Close pairs: grid neighbours first (in a shuffled order), then any pairs.
  std::vector<std::pair<int, int>> candidates;
  for (int a = 0; a < o.bodies; ++a)
    for (int b = a + 1; b < o.bodies; ++b)
      if ((centre[static_cast<std::size_t>(a)] - centre[static_cast<std::size_t>(b)]).norm() < 1.5 * o.diameter)
        candidates.emplace_back(a, b);
  for (std::size_t k = candidates.size(); k > 1; --k)
    std::swap(candidates[k - 1], candidates[static_cast<std::size_t>(random.index(static_cast<int>(k)))]);
  while (static_cast<int>(candidates.size()) < o.pairs && o.bodies > 1) {
    const int a = random.index(o.bodies), b = random.index(o.bodies);
    if (a != b) candidates.emplace_back(std::min(a, b), std::max(a, b));
  }
  candidates.resize(static_cast<std::size_t>(std::min<int>(o.pairs, static_cast<int>(candidates.size()))));

  ProblemBuilder builder;
  const double d2 = o.diameter * o.diameter;
  for (int i = 0; i < o.bodies; ++i) {
    for (int k = 0; k < 3; ++k) {  // Δx: |Δx − t|² = ΔxᵀΔx − 2tᵀΔx + tᵀt
      double t = o.target_scale * (random.uniform(-0.05, 0.05) - (k == 2 ? 0.05 : 0.0)) * o.diameter;
      t *= 1.0 + o.target_perturbation;
      const int j = builder.add_variable();
      builder.add_quadratic(j, j, 2.0);
      builder.add_linear(j, -2.0 * t);
      builder.add_constant(t * t);
    }
    for (int k = 0; k < 3; ++k) {  // Δr: D²|Δr − t|², |Δr_k| ≤ 0.1
      const double t = o.target_scale * random.uniform(-0.05, 0.05) * (1.0 + o.target_perturbation);
      const int j = builder.add_variable(-0.1, 0.1);
      builder.add_quadratic(j, j, 2.0 * d2);
      builder.add_linear(j, -2.0 * d2 * t);
      builder.add_constant(d2 * t * t);
    }
  }
  SyntheticProblem out;
  out.body_variables = builder.num_variables();

  struct Row {
    std::vector<std::pair<int, double>> entries;
    double lower, upper;
  };
  std::vector<Row> rows;
  for (const auto& [a, b] : candidates) {
    const Eigen::Vector3d& xa = centre[static_cast<std::size_t>(a)];
    const Eigen::Vector3d& xb = centre[static_cast<std::size_t>(b)];
    Eigen::Vector3d n = (xb - xa).normalized() +
                        0.05 * Eigen::Vector3d(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    n.normalize();
    Eigen::Vector3d nx = n.unitOrthogonal();
    const Eigen::Vector3d ny = n.cross(nx);
    const Eigen::Vector3d mid = 0.5 * (xa + xb);
    const int dx = builder.add_variable(), dy = builder.add_variable(), dd = builder.add_variable();
    for (int side_b = 0; side_b < 2; ++side_b) {
      const int body = side_b ? b : a;
      const Eigen::Vector3d& x = side_b ? xb : xa;
      for (int v = 0; v < o.vertices_per_side; ++v) {
        // A vertex in the slab on its own side of the plane (separated by ≤ 1% of D).
        const double gap = random.uniform(0.0, 0.01) * o.diameter;
        const Eigen::Vector3d q = mid + (side_b ? gap : -gap) * n +
                                  o.diameter * (random.uniform(-0.3, 0.3) * nx + random.uniform(-0.3, 0.3) * ny);
        Row row;
        const Eigen::Vector3d rot = -n.cross(q - x);
        for (int k = 0; k < 3; ++k) row.entries.emplace_back(6 * body + k, n[k]);
        for (int k = 0; k < 3; ++k) row.entries.emplace_back(6 * body + 3 + k, rot[k]);
        row.entries.emplace_back(dx, nx.dot(q));
        row.entries.emplace_back(dy, ny.dot(q));
        row.entries.emplace_back(dd, -1.0);
        if (side_b) {  // (12): ... ≥ −n·q_b
          row.lower = -n.dot(q);
          row.upper = kInfinity;
        } else {  // (11): ... ≤ −n·q_a
          row.lower = -kInfinity;
          row.upper = -n.dot(q);
        }
        rows.push_back(std::move(row));
      }
    }
  }
  const int base_rows = static_cast<int>(rows.size());
  for (int k = 0; k < o.duplicated_rows && base_rows > 0; ++k) rows.push_back(rows[static_cast<std::size_t>(random.index(base_rows))]);
  for (int k = 0; k < o.nearly_parallel_rows && base_rows > 0; ++k) {
    Row row = rows[static_cast<std::size_t>(random.index(base_rows))];
    for (auto& entry : row.entries) entry.second *= 1.0 + 1e-9 * random.uniform(-1, 1);
    rows.push_back(std::move(row));
  }
  for (int k = 0; k < o.contradictions && base_rows > 0; ++k) {
    Row row = rows[static_cast<std::size_t>(random.index(base_rows))];
    // aᵀx ≤ u becomes aᵀx ≥ u + 0.5 (and the mirror for ≥ rows).
    if (std::isfinite(row.upper)) {
      row.lower = row.upper + 0.5;
      row.upper = kInfinity;
    } else {
      row.upper = row.lower - 0.5;
      row.lower = -kInfinity;
    }
    rows.push_back(std::move(row));
  }
  for (const Row& row : rows) {
    const int r = builder.add_row(row.lower, row.upper);
    for (const auto& [col, value] : row.entries) builder.add_coefficient(r, col, value);
  }
  builder.build(out.problem);
  out.problem.name = "SYNTHETIC";
  return out;
}

}  // namespace oba::qp::testing
