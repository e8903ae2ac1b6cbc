#include "oba/collision/broad_phase.h"

#include <algorithm>
#include <array>
#include <numeric>

namespace oba::collision {
namespace {

constexpr int kLeafSize = 4;

std::uint64_t pair_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}

Aabb merged(const Aabb& a, const Aabb& b) { return Aabb{a.lo.cwiseMin(b.lo), a.hi.cwiseMax(b.hi)}; }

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

// Builds the subtree over items_[begin, end) and returns its node index.
int BroadPhase::build(int begin, int end) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Aabb box = proxies_[static_cast<size_t>(items_[static_cast<size_t>(begin)])].box;
  Vec3 clo = 0.5 * (box.lo + box.hi), chi = clo;
  for (int i = begin + 1; i < end; ++i) {
    const Aabb& b = proxies_[static_cast<size_t>(items_[static_cast<size_t>(i)])].box;
    box = merged(box, b);
    const Vec3 c = 0.5 * (b.lo + b.hi);
    clo = clo.cwiseMin(c);
    chi = chi.cwiseMax(c);
  }
  nodes_[static_cast<size_t>(index)].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[static_cast<size_t>(index)].first = begin;
    nodes_[static_cast<size_t>(index)].count = end - begin;
    return index;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  // Median split by box centre; ties by index, so the tree is deterministic.
  const auto centre_less = [this, axis](int i, int j) {
    const Aabb& a = proxies_[static_cast<size_t>(i)].box;
    const Aabb& b = proxies_[static_cast<size_t>(j)].box;
    const double ca = a.lo[axis] + a.hi[axis], cb = b.lo[axis] + b.hi[axis];
    return ca != cb ? ca < cb : i < j;
  };
  std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end, centre_less);
  const int left = build(begin, mid);
  const int right = build(mid, end);
  nodes_[static_cast<size_t>(index)].left = left;
  nodes_[static_cast<size_t>(index)].right = right;
  return index;
}

// New boxes for the old topology; returns the total area of the nodes.
double BroadPhase::refit() {
  double area = 0.0;
  for (size_t n = nodes_.size(); n-- > 0;) {
    Node& node = nodes_[n];
    if (node.left < 0) {
      node.box = proxies_[static_cast<size_t>(items_[static_cast<size_t>(node.first)])].box;
      for (int i = 1; i < node.count; ++i) {
        node.box = merged(node.box, proxies_[static_cast<size_t>(items_[static_cast<size_t>(node.first + i)])].box);
      }
    } else {
      node.box = merged(nodes_[static_cast<size_t>(node.left)].box, nodes_[static_cast<size_t>(node.right)].box);
    }
    area += node.box.area();
  }
  return area;
}

const std::vector<PartPair>& BroadPhase::find_pairs(const World& world, std::span<const Pose> poses, double margin,
                                                    std::span<const int> bodies) {
  pairs_.clear();
  const double grow = 0.5 * margin;
  const size_t previous = proxies_.size();
  proxies_.clear();
  dynamic_.resize(world.bodies.size());
  const size_t count = bodies.empty() ? world.bodies.size() : bodies.size();
  for (size_t k_body = 0; k_body < count; ++k_body) {
    const size_t b = bodies.empty() ? k_body : static_cast<size_t>(bodies[k_body]);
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

  const bool refittable = !nodes_.empty() && previous == proxies_.size();
  if (!refittable || refit() > (4.0 / 3.0) * built_area_) {
    items_.resize(proxies_.size());
    std::iota(items_.begin(), items_.end(), 0);
    nodes_.clear();
    build(0, static_cast<int>(items_.size()));
    built_area_ = 0.0;
    for (const Node& node : nodes_) built_area_ += node.box.area();
    ++rebuilds_;
  }

  // Each part queries the tree; a pair is reported by its lower proxy index.
  std::array<int, 128> stack{};
  for (int i = 0; i < static_cast<int>(proxies_.size()); ++i) {
    const Proxy& p = proxies_[static_cast<size_t>(i)];
    const bool p_dynamic = dynamic_[static_cast<size_t>(p.body)] != 0;
    const size_t first_pair = pairs_.size();
    int top = 0;
    stack[static_cast<size_t>(top++)] = 0;
    while (top > 0) {
      const Node& node = nodes_[static_cast<size_t>(stack[static_cast<size_t>(--top)])];
      if (!node.box.overlaps(p.box)) continue;
      if (node.left >= 0) {
        stack[static_cast<size_t>(top++)] = node.left;
        stack[static_cast<size_t>(top++)] = node.right;
        continue;
      }
      for (int k = 0; k < node.count; ++k) {
        const int j = items_[static_cast<size_t>(node.first + k)];
        if (j <= i) continue;
        const Proxy& q = proxies_[static_cast<size_t>(j)];
        if (q.body == p.body || !q.box.overlaps(p.box)) continue;
        if (!p_dynamic && !dynamic_[static_cast<size_t>(q.body)]) continue;
        if (!linked_.empty() && std::binary_search(linked_.begin(), linked_.end(), pair_key(p.body, q.body))) continue;
        // Proxies are in body order and j > i, so p.body < q.body.
        pairs_.push_back(PartPair{p.body, p.part, q.body, q.part});
      }
    }
    // Proxies come in (body, part) order, so sorting each one's pairs sorts all.
    std::sort(pairs_.begin() + static_cast<std::ptrdiff_t>(first_pair), pairs_.end());
  }
  return pairs_;
}

}  // namespace oba::collision
