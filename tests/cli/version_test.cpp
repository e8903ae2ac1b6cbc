// `oba --version` prints the project's version, the one of project(VERSION)
// in CMakeLists.txt, and the commit the library was built from, as
// oba::version() and oba::git_commit() give them (oba/api/version.h).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "oba/api/version.h"
#include "run_oba.h"

namespace {

namespace fs = std::filesystem;

TEST(Version, PrintsTheProjectVersionAndCommit) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("oba_cli_" + std::to_string(getpid()) + "_version");
  fs::create_directories(dir);
  const oba_cli_test::CommandOutput o = oba_cli_test::run_oba("--version", dir);
  fs::remove_all(dir);
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.out, std::string("oba ") + OBA_PROJECT_VERSION + " (commit " + oba::git_commit() + ")\n");
  EXPECT_EQ(o.err, "");
  EXPECT_STREQ(oba::version(), OBA_PROJECT_VERSION);
  EXPECT_STREQ(OBA_VERSION_STRING, OBA_PROJECT_VERSION);
}

}  // namespace
