// A record of every QP the stages solve, for the efficiency experiment of
// section 4 (Figure 9: time per QP against the number of close pairs).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "oba/qp/problem.h"
#include "oba/qp/qps.h"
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

inline const char* stage_name(QpStage stage) {
  switch (stage) {
    case QpStage::kPosition: return "position";
    case QpStage::kMomentum: return "momentum";
    case QpStage::kAcceleration: return "acceleration";
  }
  return "?";
}

// Appends one record per solve when a stage has been given a log, and, when
// `dump_dir` is set, writes each QP there as a QPS file that `oba qp solve`
// replays: frame00012-position-03.qps.
class QpLog {
 public:
  std::vector<QpRecord> records;
  int frame = 0;
  std::string dump_dir;

  void add(QpStage stage, const qp::Problem& p, int pairs, const qp::Result& r) {
    records.push_back(QpRecord{frame, stage, p.num_variables(), p.num_constraints(), pairs, r.iterations,
                               r.seconds, r.status});
    if (dump_dir.empty()) return;
    int in_frame = 0;
    for (const QpRecord& q : records) in_frame += (q.frame == frame && q.stage == stage) ? 1 : 0;
    char name[64];
    std::snprintf(name, sizeof name, "/frame%05d-%s-%02d.qps", frame, stage_name(stage), in_frame);
    qp::write_qps_file(dump_dir + name, p);
  }
};

}  // namespace oba
