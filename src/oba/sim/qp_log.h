// A record of every QP the stages solve, for the efficiency experiment of
// section 4 (Figure 9: time per QP against the number of close pairs).
#pragma once

#include <vector>

#include "oba/qp/problem.h"
#include "oba/qp/solver.h"

namespace oba {

enum class QpStage { kPosition, kMomentum, kAcceleration };

struct QpRecord {
  int frame = 0;  // the frame being computed, 1-based
  QpStage stage = QpStage::kPosition;
  int variables = 0;
  int constraints = 0;
  int pairs = 0;  // close pairs (position) or contacts (momentum, acceleration)
  int iterations = 0;
  double seconds = 0.0;
  qp::Status status = qp::Status::Optimal;
};

// Appends one record per solve when a stage has been given a log.
class QpLog {
 public:
  std::vector<QpRecord> records;
  int frame = 0;

  void add(QpStage stage, const qp::Problem& p, int pairs, const qp::Result& r) {
    records.push_back(QpRecord{frame, stage, p.num_variables(), p.num_constraints(), pairs, r.iterations,
                               r.seconds, r.status});
  }
};

}  // namespace oba
