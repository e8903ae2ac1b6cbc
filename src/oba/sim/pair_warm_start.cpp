#include "oba/sim/pair_warm_start.h"

namespace oba {
namespace {

// The number of B's rows of pair k in a QP built with `layout` of m rows.
int rows_b_of(const PositionQp::Layout& layout, size_t k) {
  const int end = k + 1 < layout.first_row.size() ? layout.first_row[k + 1] : layout.joint_row;
  return end - layout.first_row[k] - layout.rows_a[k];
}

}  // namespace

void PairWarmStart::remember(const PositionQp::Layout& layout, std::span<const ClosePair> pairs,
                             const qp::Result& result) {
  pairs_.clear();
  turns_.clear();
  if (layout.elastic || result.status != qp::Status::Optimal) return;
  for (size_t k = 0; k < layout.pair_var.size() && k < pairs.size(); ++k) {
    const ClosePair& pair = pairs[k];
    Entry e;
    const int first = layout.first_row[k], rows_a = layout.rows_a[k];
    for (int r = 0; r < rows_a; ++r) e.rows_a.emplace_back(pair.critical_a[static_cast<size_t>(r)], result.y[first + r]);
    for (int r = 0; r < rows_b_of(layout, k); ++r)
      e.rows_b.emplace_back(pair.critical_b[static_cast<size_t>(r)], result.y[first + rows_a + r]);
    e.tilt_z[0] = result.z[layout.pair_var[k]];
    e.tilt_z[1] = result.z[layout.pair_var[k] + 1];
    pairs_.emplace(pair.parts, std::move(e));
  }
  for (size_t b = 0; b < layout.turn_var.size(); ++b) {
    if (layout.turn_var[b] >= 0) turns_.emplace(static_cast<int>(b), result.z.segment<3>(layout.turn_var[b]));
  }
}

int PairWarmStart::recall(const PositionQp::Layout& layout, std::span<const ClosePair> pairs, int n, int m,
                          Eigen::Ref<Eigen::VectorXd> gy, Eigen::Ref<Eigen::VectorXd> gz) const {
  if (pairs_.empty() || layout.elastic || gy.size() != m || gz.size() != n) return 0;
  gy.setZero();
  gz.setZero();
  int matched = 0;
  // Multipliers of `vertices`, the rows from `first`, where `remembered` has them.
  auto carry = [&](const std::vector<int>& vertices, int count, int first,
                   const std::vector<std::pair<int, double>>& remembered) {
    for (int r = 0; r < count; ++r) {
      for (const auto& [vertex, multiplier] : remembered) {
        if (vertex != vertices[static_cast<size_t>(r)]) continue;
        gy[first + r] = multiplier;
        ++matched;
        break;
      }
    }
  };
  for (size_t k = 0; k < layout.pair_var.size() && k < pairs.size(); ++k) {
    const auto it = pairs_.find(pairs[k].parts);
    if (it == pairs_.end()) continue;
    const Entry& e = it->second;
    carry(pairs[k].critical_a, layout.rows_a[k], layout.first_row[k], e.rows_a);
    carry(pairs[k].critical_b, rows_b_of(layout, k), layout.first_row[k] + layout.rows_a[k], e.rows_b);
    gz[layout.pair_var[k]] = e.tilt_z[0];
    gz[layout.pair_var[k] + 1] = e.tilt_z[1];
  }
  for (size_t b = 0; b < layout.turn_var.size(); ++b) {
    if (layout.turn_var[b] < 0) continue;
    const auto it = turns_.find(static_cast<int>(b));
    if (it != turns_.end()) gz.segment<3>(layout.turn_var[b]) = it->second;
  }
  return matched;
}

}  // namespace oba
