// The scenes of docs/first-scene.md (scenes/first/) load without warnings
// and run: `oba run` for a few frames writes the three outputs, one
// statistics row per frame.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "oba/io/stats_reader.h"

namespace {

namespace fs = std::filesystem;

TEST(FirstScene, TheGuidesScenesLoadAndRun) {
  for (const std::string& name : {std::string("boxes"), std::string("mesh")}) {
    const fs::path dir = fs::path(::testing::TempDir()) / ("oba_first_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    const fs::path err = dir.string() + ".stderr";
    const std::string cmd = std::string(OBA_EXE) + " run " + OBA_SOURCE_DIR + "/scenes/first/" + name +
                            ".json --frames 5 --quiet --out " + dir.string() + " 2> " + err.string();
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
    std::ifstream f(err);
    std::ostringstream text;
    text << f.rdbuf();
    EXPECT_EQ(text.str().find("warning"), std::string::npos) << text.str();
    for (const char* file : {"animation.glb", "trajectory.csv", "stats.csv"}) EXPECT_TRUE(fs::exists(dir / file)) << file;
    oba::Result<oba::StatsTable> stats = oba::read_stats(dir / "stats.csv");
    ASSERT_TRUE(stats.ok()) << stats.error();
    EXPECT_EQ(stats.value().rows.size(), 5u) << name;
    fs::remove_all(dir);
    fs::remove(err);
  }
}

}  // namespace
