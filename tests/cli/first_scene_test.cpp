// The scenes of docs/first-scene.md (scenes/first/) are the ones the guide
// shows, load without warnings and run: `oba run` for a few frames writes
// the three outputs, one statistics row per frame.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "oba/io/stats_reader.h"
#include "run_oba.h"

namespace {

namespace fs = std::filesystem;

using oba_cli_test::slurp;

TEST(FirstScene, TheGuideShowsTheFilesAsTheyAre) {
  const std::string guide = slurp(OBA_SOURCE_DIR "/docs/first-scene.md");
  for (const char* name : {"boxes.json", "mesh.json"}) {
    const std::string file = slurp(std::string(OBA_SOURCE_DIR) + "/scenes/first/" + name);
    ASSERT_FALSE(file.empty()) << name;
    EXPECT_NE(guide.find("```json\n" + file + "```\n"), std::string::npos) << name << " differs from the guide's copy";
  }
}

TEST(FirstScene, TheGuidesScenesLoadAndRun) {
  for (const std::string& name : {std::string("boxes"), std::string("mesh")}) {
    const fs::path dir = fs::path(::testing::TempDir()) / ("oba_first_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const oba_cli_test::CommandOutput o = oba_cli_test::run_oba(
        "run " + std::string(OBA_SOURCE_DIR) + "/scenes/first/" + name + ".json --frames 5 --quiet --out " + dir.string(),
        dir);
    ASSERT_EQ(o.code, 0) << name << "\n" << o.err;
    EXPECT_EQ(o.err.find("warning"), std::string::npos) << o.err;
    for (const char* file : {"animation.glb", "trajectory.csv", "stats.csv"}) EXPECT_TRUE(fs::exists(dir / file)) << file;
    oba::Result<oba::StatsTable> stats = oba::read_stats(dir / "stats.csv");
    ASSERT_TRUE(stats.ok()) << stats.error();
    EXPECT_EQ(stats.value().rows.size(), 5u) << name;
    fs::remove_all(dir);
  }
}

}  // namespace
