// The scene loader's warnings reach the user: `oba validate`, `oba info` and
// `oba run` print them on standard error and still succeed, and the `--json`
// forms of validate and info list them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "run_oba.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using oba_cli_test::CommandOutput;
using oba_cli_test::run_oba;

// A folder with l.json: a floor and the L-block written as one non-convex
// OBJ part, the scene every test here warns about.
fs::path write_l_block_scene(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / (name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The L-block of scenes/meshes/l_block.obj written as one object: its two
  // boxes (0.16 and 0.128 m³) become one hull of 0.384 m³.
  std::ofstream(dir / "l.obj") << "o l_block\n"
                                  "v 0 0 0\nv 1 0 0\nv 1 0 0.4\nv 0.4 0 0.4\nv 0.4 0 1.2\nv 0 0 1.2\n"
                                  "v 0 0.4 0\nv 1 0.4 0\nv 1 0.4 0.4\nv 0.4 0.4 0.4\nv 0.4 0.4 1.2\nv 0 0.4 1.2\n"
                                  "f 1 2 3 4 5 6\nf 12 11 10 9 8 7\n"
                                  "f 1 7 8 2\nf 2 8 9 3\nf 3 9 10 4\nf 4 10 11 5\nf 5 11 12 6\nf 6 12 7 1\n";
  std::ofstream(dir / "l.json") << R"({"frames": 2,
    "materials": [{"name": "wood", "density": 700}],
    "shapes": [{"name": "slab", "type": "box", "half_extents": [3, 3, 0.5]},
               {"name": "l", "type": "obj", "file": "l.obj"}],
    "bodies": [{"name": "floor", "kind": "static", "shape": "slab", "material": "wood", "position": [0, 0, -0.5]},
               {"name": "l", "shape": "l", "material": "wood", "position": [0, 0, 0.1]}]})";
  return dir;
}

// The start of the warning's text after "<scene>:<pointer>: warning: ".
std::string l_block_warning(const fs::path& dir) {
  return (dir / "l.obj").string() +
         ": part 'l_block' (line 1) is not convex: it is simulated as its convex hull, which adds 0.096 m³ (33.3%) "
         "to its 0.288 m³";
}

TEST(SceneWarnings, ANonConvexMeshIsReportedByValidateInfoAndRun) {
  const fs::path dir = write_l_block_scene("oba_cli_warnings");
  const std::string scene = (dir / "l.json").string();
  const std::string expected = scene + ":/shapes/1/file: warning: " + l_block_warning(dir);
  for (const std::string& command : {"validate " + scene, "info " + scene,
                                    "run " + scene + " --out " + (dir / "out").string()}) {
    const CommandOutput o = run_oba(command, dir);
    EXPECT_EQ(o.code, 0) << command << "\n" << o.err;
    EXPECT_THAT(o.err, HasSubstr(expected)) << command;
    // Once, on its own line.
    EXPECT_EQ(o.err.find(expected), o.err.rfind(expected)) << command;
  }
  const CommandOutput clean = run_oba("validate " + std::string(OBA_SOURCE_DIR) + "/scenes/jacks.json", dir);
  EXPECT_EQ(clean.code, 0);
  EXPECT_THAT(clean.err, Not(HasSubstr("warning")));
}

TEST(SceneWarnings, JsonOutputListsThemWithTheirPointer) {
  const fs::path dir = write_l_block_scene("oba_cli_warnings_json");
  const std::string scene = (dir / "l.json").string();
  for (const std::string command : {"validate --json ", "info --json "}) {
    const CommandOutput o = run_oba(command + scene, dir);
    ASSERT_EQ(o.code, 0) << command << "\n" << o.err;
    // The JSON carries the warning; standard error stays free of it.
    EXPECT_THAT(o.err, Not(HasSubstr("warning"))) << command;
    const nlohmann::json j = nlohmann::json::parse(o.out);
    ASSERT_EQ(j.at("warnings").size(), 1u) << command << "\n" << o.out;
    EXPECT_EQ(j["warnings"][0].at("pointer"), "/shapes/1/file") << command;
    EXPECT_THAT(j["warnings"][0].at("message").get<std::string>(), StartsWith(l_block_warning(dir))) << command;
  }
  const CommandOutput clean = run_oba("validate --json " + std::string(OBA_SOURCE_DIR) + "/scenes/jacks.json", dir);
  ASSERT_EQ(clean.code, 0);
  EXPECT_TRUE(nlohmann::json::parse(clean.out).at("warnings").empty());
}

}  // namespace
