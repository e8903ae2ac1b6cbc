#include "oba/sim/qp_log.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "oba/sim/frame_loop.h"
#include "test_world.h"

namespace oba {
namespace {

// Every QP of a frame is recorded, and a dumped one replays to the same
// optimum with the other backend.
TEST(QpLog, RecordsAndDumpsEveryStageQp) {
  World w = test::empty_world();
  const int floor = test::add_box(w, Vec3(5, 5, 0.5), Vec3(0, 0, -0.5));
  w.bodies[floor].kind = BodyKind::kStatic;
  w.assign_mass(w.bodies[floor]);
  test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 0.52));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "oba_qp_log_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  QpLog log;
  log.dump_dir = dir.string();
  FrameLoop sim(w);
  sim.set_qp_log(&log);
  int qps = 0;
  for (int f = 0; f < 5; ++f) qps += sim.step().qps;
  ASSERT_EQ(static_cast<int>(log.records.size()), qps);
  bool saw[3] = {false, false, false};
  for (const QpRecord& r : log.records) saw[static_cast<int>(r.stage)] = true;
  EXPECT_TRUE(saw[0] && saw[1] && saw[2]);

  const QpRecord& first = log.records.front();
  char name[64];
  std::snprintf(name, sizeof name, "frame%05d-%s-01.qps", first.frame, stage_name(first.stage));
  const qp::Problem p = qp::read_qps_file((dir / name).string());
  EXPECT_EQ(p.num_variables(), first.variables);
  EXPECT_EQ(p.num_constraints(), first.constraints);
  const qp::Result oba = qp::make_solver(qp::Backend::Oba)->solve(p);
  const qp::Result clp = qp::make_solver(qp::Backend::Clp)->solve(p);
  ASSERT_EQ(oba.status, qp::Status::Optimal);
  if (clp.status == qp::Status::Optimal) {
    EXPECT_NEAR(oba.objective, clp.objective, 1e-6 * (1 + std::abs(oba.objective)));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace oba
