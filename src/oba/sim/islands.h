// Islands: the dynamic bodies that a frame must solve together. Two dynamic
// bodies are in one island when a chain of close pairs (with the look-ahead
// reach: bodies that may touch within the frame), contacts or joints links
// them; static and animated bodies link nothing, so a floor does not join
// the piles on it. Each island runs the stages of the frame on its own QPs
// (docs/frame-loop.md: islands, sleeping and threads).
#pragma once

#include <span>
#include <vector>

#include "oba/world/world.h"

namespace oba {

// A union-find forest over the bodies of a world: the islands of a frame,
// and the groups of the energy guard (FrameLoop), are its trees.
class BodyGroups {
 public:
  // Each of `bodies` bodies alone in its group.
  void reset(size_t bodies);
  // Joins the groups of two bodies (both indices of bodies).
  void link(int a, int b);
  // The group's representative: the same for every body of a group. Only
  // the bodies of that group are written, so groups may be asked at once
  // from several threads as long as each asks about its own.
  int root(int body);

 private:
  std::vector<int> parent_;
};

struct Island {
  std::vector<int> bodies;    // dynamic, increasing
  std::vector<Joint> joints;  // the world's joints of these bodies, in the world's order
};

// What collect_islands keeps from call to call, so that it allocates
// nothing once it has met the most bodies and islands: the island of each
// root, and the islands of earlier calls beyond the present count, with
// their lists' storage.
struct IslandScratch {
  std::vector<int> island_of;
  std::vector<Island> spare;
};

// The groups of `groups` that hold a body flagged in `member` (one flag per
// body), as islands of those bodies: ordered by their first body, so the
// numbering follows the bodies, not how the forest was linked.
void collect_islands(const World& world, BodyGroups& groups, std::span<const char> member,
                     std::vector<Island>& out, IslandScratch& scratch);

}  // namespace oba
