// The scene loader's warnings reach the user: `oba validate`, `oba info` and
// `oba run` print them on standard error and still succeed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct Outcome {
  int code = -1;
  std::string err;
};

Outcome oba(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(OBA_EXE) + " " + args + " > /dev/null 2> " + err.string();
  const int status = std::system(cmd.c_str());
  std::ifstream f(err);
  std::ostringstream s;
  s << f.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}

TEST(SceneWarnings, ANonConvexMeshIsReportedByValidateInfoAndRun) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("oba_cli_warnings_" + std::to_string(getpid()));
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
  const std::string scene = (dir / "l.json").string();
  const std::string expected = scene + ":/shapes/1/file: warning: " + (dir / "l.obj").string() +
                               ": part 'l_block' (line 1) is not convex: it is simulated as its convex hull, which "
                               "adds 0.096 m³ (33.3%) to its 0.288 m³";
  for (const std::string& command : {"validate " + scene, "info " + scene,
                                    "run " + scene + " --out " + (dir / "out").string()}) {
    const Outcome o = oba(command, dir);
    EXPECT_EQ(o.code, 0) << command << "\n" << o.err;
    EXPECT_THAT(o.err, HasSubstr(expected)) << command;
    // Once, on its own line.
    EXPECT_EQ(o.err.find(expected), o.err.rfind(expected)) << command;
  }
  const Outcome clean = oba("validate " + std::string(OBA_SOURCE_DIR) + "/scenes/jacks.json", dir);
  EXPECT_EQ(clean.code, 0);
  EXPECT_THAT(clean.err, Not(HasSubstr("warning")));
}

}  // namespace
