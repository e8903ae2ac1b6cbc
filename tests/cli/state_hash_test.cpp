// `oba run --hash` prints the state hash of the last frame, the number in
// the last row of stats.csv's state_hash column, read back exactly.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>

#include "oba/io/stats_reader.h"
#include "run_oba.h"

namespace {

namespace fs = std::filesystem;

TEST(StateHash, RunPrintsTheLastRowsHash) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("oba_cli_" + std::to_string(getpid()) + "_hash");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = std::string(OBA_SOURCE_DIR) + "/scenes/stack.json";
  const oba_cli_test::CommandOutput o =
      oba_cli_test::run_oba("run " + scene + " -q --frames 12 --hash --out " + (dir / "out").string(), dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const auto stats = oba::read_stats(dir / "out" / "stats.csv");
  ASSERT_TRUE(stats.ok()) << stats.error();
  const int column = stats.value().column("state_hash");
  ASSERT_GE(column, 0);
  ASSERT_EQ(stats.value().rows.size(), 12u);
  std::set<std::uint64_t> hashes;
  for (const std::vector<double>& row : stats.value().rows) hashes.insert(static_cast<std::uint64_t>(row[static_cast<size_t>(column)]));
  EXPECT_EQ(hashes.size(), 12u);  // the cubes fall: every frame has another state
  const auto last = static_cast<std::uint64_t>(stats.value().rows.back()[static_cast<size_t>(column)]);
  EXPECT_EQ(o.out, std::to_string(last) + "\n");
}

}  // namespace
