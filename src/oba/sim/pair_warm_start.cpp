#include "oba/sim/pair_warm_start.h"

#include <algorithm>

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
  entries_.clear();
  rows_.clear();
  turns_.clear();
  if (layout.elastic || result.status != qp::Status::Optimal) return;
  for (size_t k = 0; k < layout.pair_var.size() && k < pairs.size(); ++k) {
    const ClosePair& pair = pairs[k];
    Entry e;
    e.parts = pair.parts;
    const int first = layout.first_row[k];
    e.count_a = layout.rows_a[k];
    e.count_b = rows_b_of(layout, k);
    e.first_a = static_cast<int>(rows_.size());
    for (int r = 0; r < e.count_a; ++r) rows_.push_back({pair.critical_a[static_cast<size_t>(r)], result.y[first + r]});
    e.first_b = static_cast<int>(rows_.size());
    for (int r = 0; r < e.count_b; ++r)
      rows_.push_back({pair.critical_b[static_cast<size_t>(r)], result.y[first + e.count_a + r]});
    e.tilt_z[0] = result.z[layout.pair_var[k]];
    e.tilt_z[1] = result.z[layout.pair_var[k] + 1];
    entries_.push_back(e);
  }
  // S holds each pair once; sorted for recall's binary search (in place: no allocation).
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.parts < b.parts; });
  turns_.resize(layout.turn_var.size());
  for (size_t b = 0; b < layout.turn_var.size(); ++b) {
    if (layout.turn_var[b] >= 0) turns_[b] = {true, result.z.segment<3>(layout.turn_var[b])};
  }
}

int PairWarmStart::recall(const PositionQp::Layout& layout, std::span<const ClosePair> pairs, int n, int m,
                          Eigen::Ref<Eigen::VectorXd> gy, Eigen::Ref<Eigen::VectorXd> gz) const {
  if (entries_.empty() || layout.elastic || gy.size() != m || gz.size() != n) return 0;
  gy.setZero();
  gz.setZero();
  int matched = 0;
  // Multipliers of `vertices`, the rows from `first`, where the remembered rows have them.
  auto carry = [&](const std::vector<int>& vertices, int count, int first, int remembered_first,
                   int remembered_count) {
    const auto begin = rows_.begin() + remembered_first, end = begin + remembered_count;
    for (int r = 0; r < count; ++r) {
      const auto row = std::find_if(begin, end, [&](const Row& x) { return x.vertex == vertices[static_cast<size_t>(r)]; });
      if (row == end) continue;
      gy[first + r] = row->multiplier;
      ++matched;
    }
  };
  for (size_t k = 0; k < layout.pair_var.size() && k < pairs.size(); ++k) {
    const auto it = std::lower_bound(entries_.begin(), entries_.end(), pairs[k].parts,
                                     [](const Entry& e, const collision::PartPair& key) { return e.parts < key; });
    if (it == entries_.end() || it->parts != pairs[k].parts) continue;
    const Entry& e = *it;
    carry(pairs[k].critical_a, layout.rows_a[k], layout.first_row[k], e.first_a, e.count_a);
    carry(pairs[k].critical_b, rows_b_of(layout, k), layout.first_row[k] + layout.rows_a[k], e.first_b, e.count_b);
    gz[layout.pair_var[k]] = e.tilt_z[0];
    gz[layout.pair_var[k] + 1] = e.tilt_z[1];
  }
  for (size_t b = 0; b < layout.turn_var.size() && b < turns_.size(); ++b) {
    if (layout.turn_var[b] >= 0 && turns_[b].set) gz.segment<3>(layout.turn_var[b]) = turns_[b].z;
  }
  return matched;
}

}  // namespace oba
