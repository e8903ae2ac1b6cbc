// The position update's warm start across frames (issue #18): the
// multipliers of the last frame's last QP, remembered per close pair and
// critical vertex, as the guess for the first QP of the next frame, which
// qp::polish_guess takes only when it checks out exactly.
//
// Within a frame the pairs S and vertices C only grow, so a later QP finds
// an earlier one's rows by position (PositionQp::carry_duals). Across
// frames S and C start again, and the QP may hold one island's pairs or the
// world's, so a row is known by what it constrains: its pair of parts
// (collision::PartPair, global body ids), its side and its vertex id; a
// plane's tilt bounds by the pair, a body's rotation bounds by the body.
// What the last frame did not have gets 0.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "oba/qp/solver.h"
#include "oba/sim/close_pair.h"
#include "oba/sim/position_qp.h"
#include "oba/sim/stage_qp.h"

namespace oba {

class PairWarmStart {
 public:
  // Replaces the memory by the multipliers of `result`, a QP built with
  // `layout` for the first layout.pair_var.size() pairs of `pairs`. An
  // elastic QP leaves the memory empty.
  void remember(const PositionQp::Layout& layout, std::span<const ClosePair> pairs, const qp::Result& result);

  // The guess (y, z) for a QP of n variables and m rows built with `layout`
  // for `pairs`; returns how many of its vertex rows got a remembered
  // multiplier (0: nothing to try).
  // y and z are the guess's storage, of sizes m and n (the heads of grown
  // buffers: no allocation).
  int recall(const PositionQp::Layout& layout, std::span<const ClosePair> pairs, int n, int m,
             Eigen::Ref<Eigen::VectorXd> y, Eigen::Ref<Eigen::VectorXd> z) const;

  void clear() {
    entries_.clear();
    rows_.clear();
    turns_.clear();
    backoff.reset();
  }

  // When the position update tries recall's guess (stage_qp.h).
  GuessBackoff backoff;

 private:
  // The memory is flat and its vectors only grow, so that remembering a
  // frame like the last allocates nothing: one entry per pair, sorted by
  // parts, whose rows sit in rows_.
  struct Entry {
    collision::PartPair parts;
    int first_a = 0, count_a = 0, first_b = 0, count_b = 0;  // in rows_
    double tilt_z[2] = {0.0, 0.0};                           // δx, δy bounds
  };
  struct Row {
    int vertex = 0;
    double multiplier = 0.0;
  };
  struct Turn {
    bool set = false;
    Vec3 z = Vec3::Zero();  // multipliers of the body's Δr bounds
  };
  std::vector<Entry> entries_;
  std::vector<Row> rows_;
  std::vector<Turn> turns_;  // per body
};

}  // namespace oba
