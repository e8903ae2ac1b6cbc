#include "oba/sim/islands.h"

#include <utility>

namespace oba {

void BodyGroups::reset(size_t bodies) {
  parent_.resize(bodies);
  for (size_t i = 0; i < bodies; ++i) parent_[i] = static_cast<int>(i);
}

void BodyGroups::link(int a, int b) { parent_[static_cast<size_t>(root(a))] = root(b); }

int BodyGroups::root(int body) {
  int root = body;
  while (parent_[static_cast<size_t>(root)] != root) root = parent_[static_cast<size_t>(root)];
  while (parent_[static_cast<size_t>(body)] != root) {
    const int next = parent_[static_cast<size_t>(body)];
    parent_[static_cast<size_t>(body)] = root;
    body = next;
  }
  return root;
}

void collect_islands(const World& world, BodyGroups& groups, std::span<const char> member,
                     std::vector<Island>& out, IslandScratch& scratch) {
  // The island of each root, numbered on its first body.
  std::vector<int>& island_of = scratch.island_of;
  island_of.assign(member.size(), -1);
  size_t count = 0;
  for (size_t i = 0; i < member.size(); ++i) {
    if (member[i] == 0) continue;
    int& island = island_of[static_cast<size_t>(groups.root(static_cast<int>(i)))];
    if (island < 0) {
      island = static_cast<int>(count++);
      if (out.size() < count) {
        out.emplace_back();
        if (!scratch.spare.empty()) {
          out.back() = std::move(scratch.spare.back());
          scratch.spare.pop_back();
        }
      }
      out[count - 1].bodies.clear();
      out[count - 1].joints.clear();
    }
    out[static_cast<size_t>(island)].bodies.push_back(static_cast<int>(i));
  }
  while (out.size() > count) {
    scratch.spare.push_back(std::move(out.back()));
    out.pop_back();
  }
  for (const Joint& j : world.joints) {
    const int body = member[static_cast<size_t>(j.body_a)] != 0 ? j.body_a : j.body_b;
    if (body < 0 || member[static_cast<size_t>(body)] == 0) continue;
    out[static_cast<size_t>(island_of[static_cast<size_t>(groups.root(body))])].joints.push_back(j);
  }
}

}  // namespace oba
