#include "oba/collision/broad_phase.h"

#include <algorithm>
#include <numeric>

namespace oba::collision {
namespace {

std::uint64_t pair_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}

}  // namespace

Aabb part_aabb(const ConvexPart& part, const Mat3& rotation, const Vec3& position) {
  Aabb box;
  if (part.is_sphere()) {
    const Vec3 c = rotation * part.center + position;
    box.lo = c.array() - part.radius;
    box.hi = c.array() + part.radius;
    return box;
  }
  const auto& v = part.polyhedron.vertices();
  box.lo = box.hi = rotation * v[0];
  for (size_t i = 1; i < v.size(); ++i) {
    const Vec3 q = rotation * v[i];
    box.lo = box.lo.cwiseMin(q);
    box.hi = box.hi.cwiseMax(q);
  }
  box.lo += position;
  box.hi += position;
  return box;
}

void BroadPhase::sort_along(int axis) {
  const auto key = [this, axis](int i) { return proxies_[static_cast<size_t>(i)].box.lo[axis]; };
  const auto less = [&](int i, int j) { return key(i) != key(j) ? key(i) < key(j) : i < j; };
  if (axis == axis_ && order_.size() == proxies_.size()) {
    // Insertion sort of last call's order: linear when little moved.
    const size_t limit = 16 * order_.size() + 64;
    size_t moves = 0;
    for (size_t i = 1; i < order_.size() && moves <= limit; ++i) {
      const int x = order_[i];
      size_t j = i;
      for (; j > 0 && less(x, order_[j - 1]); --j) order_[j] = order_[j - 1];
      order_[j] = x;
      moves += i - j;
    }
    if (moves <= limit) return;
  } else {
    order_.resize(proxies_.size());
    std::iota(order_.begin(), order_.end(), 0);
  }
  std::sort(order_.begin(), order_.end(), less);
}

const std::vector<PartPair>& BroadPhase::find_pairs(const World& world, std::span<const Pose> poses, double margin) {
  pairs_.clear();
  const double grow = 0.5 * margin;
  proxies_.clear();
  dynamic_.resize(world.bodies.size());
  for (size_t b = 0; b < world.bodies.size(); ++b) {
    const Body& body = world.bodies[b];
    dynamic_[b] = body.is_dynamic() ? 1 : 0;
    const Mat3 r = poses[b].rotation();
    const auto& parts = world.shape_of(body).parts();
    for (size_t k = 0; k < parts.size(); ++k) {
      Proxy p;
      p.box = part_aabb(parts[k], r, poses[b].position);
      p.box.lo.array() -= grow;
      p.box.hi.array() += grow;
      p.body = static_cast<int>(b);
      p.part = static_cast<int>(k);
      proxies_.push_back(p);
    }
  }
  linked_.clear();
  for (const Joint& j : world.joints) {
    if (j.body_a >= 0 && j.body_b >= 0) linked_.push_back(pair_key(j.body_a, j.body_b));
  }
  std::sort(linked_.begin(), linked_.end());
  if (proxies_.size() < 2) return pairs_;

  // The axis of largest variance of the box centres; kept unless another
  // spreads clearly more, so that the sorted order stays reusable.
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  for (const Proxy& p : proxies_) {
    const Vec3 c = 0.5 * (p.box.lo + p.box.hi);
    sum += c;
    sum2 += c.cwiseProduct(c);
  }
  const double n = static_cast<double>(proxies_.size());
  const Vec3 variance = sum2 / n - (sum / n).cwiseProduct(sum / n);
  int axis = 0;
  variance.maxCoeff(&axis);
  if (axis_ >= 0 && variance[axis_] * 1.25 >= variance[axis]) axis = axis_;
  sort_along(axis);
  axis_ = axis;

  sorted_.resize(order_.size());
  for (size_t i = 0; i < order_.size(); ++i) sorted_[i] = proxies_[static_cast<size_t>(order_[i])];
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  for (size_t i = 0; i < sorted_.size(); ++i) {
    const Proxy& p = sorted_[i];
    const double end = p.box.hi[axis];
    for (size_t j = i + 1; j < sorted_.size() && sorted_[j].box.lo[axis] <= end; ++j) {
      const Proxy& q = sorted_[j];
      if (q.body == p.body) continue;
      if (q.box.lo[u] > p.box.hi[u] || p.box.lo[u] > q.box.hi[u]) continue;
      if (q.box.lo[v] > p.box.hi[v] || p.box.lo[v] > q.box.hi[v]) continue;
      if (!dynamic_[static_cast<size_t>(p.body)] && !dynamic_[static_cast<size_t>(q.body)]) continue;
      if (!linked_.empty() && std::binary_search(linked_.begin(), linked_.end(), pair_key(p.body, q.body))) continue;
      pairs_.push_back(p.body < q.body ? PartPair{p.body, p.part, q.body, q.part}
                                       : PartPair{q.body, q.part, p.body, p.part});
    }
  }
  std::sort(pairs_.begin(), pairs_.end());
  return pairs_;
}

}  // namespace oba::collision
