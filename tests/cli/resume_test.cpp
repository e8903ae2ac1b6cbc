// `oba run --checkpoint-every` and `oba run --resume`: a run stopped part-way
// (and cut mid-line, as a kill leaves it) and resumed produces the same
// trajectory, statistics (but for wall-clock times) and animation, byte for
// byte, as a run that never stopped. Also the files `oba run --contacts`
// writes and reports, and `oba bench` on short runs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "oba/io/stats_reader.h"
#include "run_oba.h"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("oba_cli_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int oba(const std::string& args) {
  const std::string cmd = std::string(OBA_EXE) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The standard error of a command that must succeed.
std::string oba_stderr(const std::string& args, const fs::path& dir) {
  const oba_cli_test::CommandOutput o = oba_cli_test::run_oba(args, dir);
  EXPECT_EQ(o.code, 0) << args << "\n" << o.err;
  return o.err;
}

using oba_cli_test::slurp;

const std::string kStack = std::string(OBA_SOURCE_DIR) + "/scenes/stack.json";

// The stack's cubes land on each other from frame 10 on, so the frames after
// the checkpoint have contacts, impulses and accelerations to get right.
TEST(Resume, StoppedAndResumedRunEqualsUninterruptedOne) {
  const fs::path whole = fresh_dir("whole"), part = fresh_dir("part");
  ASSERT_EQ(oba("run " + kStack + " -q --frames 36 --checkpoint-every 12 --out " + whole.string()), 0);
  // Stopped after frame 30: its last checkpoint is frame 24.
  ASSERT_EQ(oba("run " + kStack + " -q --frames 30 --checkpoint-every 12 --out " + part.string()), 0);
  ASSERT_TRUE(fs::exists(part / "checkpoint.txt"));
  { std::ofstream(part / "trajectory.csv", std::ios::app) << "31,1.0333,0,flo"; }  // killed mid-write
  ASSERT_EQ(oba("run -q --resume " + part.string() + " --frames 36"), 0);

  EXPECT_TRUE(slurp(whole / "trajectory.csv") == slurp(part / "trajectory.csv"));
  EXPECT_TRUE(slurp(whole / "animation.glb") == slurp(part / "animation.glb"));
  const auto a = oba::read_stats(whole / "stats.csv"), b = oba::read_stats(part / "stats.csv");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.value().rows.size(), 36u);
  ASSERT_EQ(b.value().rows.size(), 36u);
  for (size_t c = 0; c < a.value().columns.size(); ++c) {
    const std::string& name = a.value().columns[c];
    if (name == "seconds" || name.ends_with("_seconds")) continue;  // wall clock
    for (size_t r = 0; r < 36; ++r) EXPECT_EQ(a.value().rows[r][c], b.value().rows[r][c]) << name << " frame " << r + 1;
  }
  EXPECT_GT(a.value().rows[35][static_cast<size_t>(a.value().column("contacts"))], 0);
}

// The contacts of the frames before the checkpoint are kept, those after it
// recomputed; the resume needs no --contacts: it goes on as the run did.
TEST(Resume, KeepsContactsCsvByteIdenticalToAnUninterruptedRun) {
  const fs::path whole = fresh_dir("contacts_whole"), part = fresh_dir("contacts_part");
  ASSERT_EQ(oba("run " + kStack + " -q --frames 36 --contacts --checkpoint-every 12 --out " + whole.string()), 0);
  ASSERT_EQ(oba("run " + kStack + " -q --frames 30 --contacts --checkpoint-every 12 --out " + part.string()), 0);
  { std::ofstream(part / "contacts.csv", std::ios::app) << "31,cube"; }  // killed mid-write
  ASSERT_EQ(oba("run -q --resume " + part.string() + " --frames 36"), 0);
  const std::string contacts = slurp(whole / "contacts.csv");
  EXPECT_NE(contacts.find("\n20,"), std::string::npos);  // rows before the checkpoint at 24
  EXPECT_TRUE(contacts == slurp(part / "contacts.csv"));
  EXPECT_FALSE(fs::exists(part / "contacts.csv.resume"));
}

TEST(Resume, RefusesContactsForARunStartedWithoutThem) {
  const fs::path dir = fresh_dir("contacts_late"), out = dir / "out";
  ASSERT_EQ(oba("run " + kStack + " -q --frames 6 --checkpoint-every 3 --out " + out.string()), 0);
  const oba_cli_test::CommandOutput o = oba_cli_test::run_oba("run -q --resume " + out.string() + " --contacts", dir);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--contacts: the run was started without it"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out / "contacts.csv"));
}

TEST(Resume, RefusesAFolderWithoutCheckpoint) {
  const fs::path dir = fresh_dir("none");
  EXPECT_EQ(oba("run -q --resume " + dir.string()), 3);
  EXPECT_EQ(oba("run -q"), 2);  // neither a scene nor --resume
}

// The islands of Many-piles on 1 and 2 threads: the same trajectory, byte for byte.
TEST(Run, ThreadsDoNotChangeTheTrajectory) {
  const std::string piles = std::string(OBA_SOURCE_DIR) + "/scenes/many-piles.json";
  const fs::path one = fresh_dir("threads1"), two = fresh_dir("threads2");
  ASSERT_EQ(oba("run " + piles + " -q --frames 3 --threads 1 --out " + one.string()), 0);
  ASSERT_EQ(oba("run " + piles + " -q --frames 3 --threads 2 --out " + two.string()), 0);
  EXPECT_TRUE(slurp(one / "trajectory.csv") == slurp(two / "trajectory.csv"));
  EXPECT_EQ(oba("run " + piles + " -q --frames 1 --threads -1 --out " + one.string()), 2);
}

TEST(Run, ListsContactsCsvAmongTheFilesWritten) {
  const fs::path dir = fresh_dir("contacts"), out = dir / "out";
  const std::string err = oba_stderr("run " + kStack + " --frames 15 --contacts --out " + out.string(), dir);
  EXPECT_NE(err.find("wrote " + out.string() + "/{animation.glb, trajectory.csv, stats.csv, contacts.csv}\n"),
            std::string::npos)
      << err;
  // The first cube lands at frame 10, so the file has rows beyond its header.
  EXPECT_NE(slurp(out / "contacts.csv").find("\n15,"), std::string::npos);
}

// A contacts.csv of an earlier run would be drawn by the viewer over the new run's animation.
TEST(Run, WithoutContactsRemovesAStaleContactsCsv) {
  const fs::path dir = fresh_dir("stale"), out = dir / "out";
  ASSERT_EQ(oba("run " + kStack + " -q --frames 2 --contacts --out " + out.string()), 0);
  ASSERT_TRUE(fs::exists(out / "contacts.csv"));
  const std::string err = oba_stderr("run " + kStack + " --frames 2 --out " + out.string(), dir);
  EXPECT_FALSE(fs::exists(out / "contacts.csv"));
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
  EXPECT_NE(err.find("wrote " + out.string() + "/{animation.glb, trajectory.csv, stats.csv}\n"), std::string::npos)
      << err;
}

TEST(Bench, PrintsTable2ColumnsBesideThePapers) {
  const fs::path dir = fresh_dir("bench");
  ASSERT_EQ(oba("bench stack pendulum -q --frames 3 --out " + dir.string()), 0);
  const std::string csv = slurp(dir / "bench.csv");
  EXPECT_NE(csv.find("\nstack,10,10,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\npendulum,6,6,"), std::string::npos) << csv;
  // The paper's Stack: 6.6 close pairs, 29 collisions, 25.7 contacts, 600 frames, 0.9 s.
  EXPECT_NE(csv.find(",6.6,29,25.7,600,0.9,3,0\n"), std::string::npos) << csv;
  EXPECT_NE(slurp(dir / "bench.md").find("| stack | 10 (10) |"), std::string::npos);
}

// The rd_seconds column (the 14th) of the scene's row of bench.csv.
double rd_seconds(const fs::path& dir) {
  std::istringstream rows(slurp(dir / "bench.csv"));
  std::string line;
  std::getline(rows, line);  // the header
  std::getline(rows, line);
  std::istringstream cells(line);
  std::string cell;
  for (int c = 0; c < 14; ++c) std::getline(cells, cell, ',');
  return std::stod(cell);
}

TEST(Bench, CMaxOverridesTheScenesHybridSettings) {
  // The Hybrid scene runs retroactive detection (c_max = 1); --c-max 0 is
  // the same scene in pure OBA, without it.
  const fs::path hybrid = fresh_dir("bench_hybrid"), pure = fresh_dir("bench_pure");
  ASSERT_EQ(oba("bench hybrid -q --frames 2 --out " + hybrid.string()), 0);
  ASSERT_EQ(oba("bench hybrid -q --frames 2 --c-max 0 --out " + pure.string()), 0);
  EXPECT_GT(rd_seconds(hybrid), 0.0);
  EXPECT_EQ(rd_seconds(pure), 0.0);
  EXPECT_EQ(oba("bench hybrid -q --frames 2 --c-max -1 --out " + pure.string()), 2);
}

}  // namespace
