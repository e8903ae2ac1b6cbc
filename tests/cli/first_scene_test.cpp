// The scenes of docs/first-scene.md (scenes/first/) are the ones the guide
// shows, load without warnings and run: `oba run` for a few frames writes
// the three outputs, one statistics row per frame.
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

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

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
    const fs::path err = dir.string() + ".stderr";
    const std::string cmd = std::string(OBA_EXE) + " run " + OBA_SOURCE_DIR + "/scenes/first/" + name +
                            ".json --frames 5 --quiet --out " + dir.string() + " 2> " + err.string();
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
    const std::string text = slurp(err);
    EXPECT_EQ(text.find("warning"), std::string::npos) << text;
    for (const char* file : {"animation.glb", "trajectory.csv", "stats.csv"}) EXPECT_TRUE(fs::exists(dir / file)) << file;
    oba::Result<oba::StatsTable> stats = oba::read_stats(dir / "stats.csv");
    ASSERT_TRUE(stats.ok()) << stats.error();
    EXPECT_EQ(stats.value().rows.size(), 5u) << name;
    fs::remove_all(dir);
    fs::remove(err);
  }
}

}  // namespace
