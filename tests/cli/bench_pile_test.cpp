// `oba bench pile --cubes N`: the generated pile's row in the table, its
// scene file for `oba run`, and the command lines refused with exit code 2
// and a message naming the option (docs/cli.md).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "run_oba.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Output = oba_cli_test::CommandOutput;

const fs::path kScratch = oba_cli_test::scratch_folder("oba_bench_pile");

Output oba(const std::string& args) { return oba_cli_test::run_oba(args, kScratch); }

const std::string kOut = " --out " + (kScratch / "bench").string();

TEST(BenchPile, RunsThePileOfTheCubesGivenAsARowOfItsName) {
  const Output o = oba("bench pile --cubes 27 --frames 2" + kOut);
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("oba bench: pile-27 (generated: pile-1000's recipe at 27 cubes), 2 frames\n"));
  EXPECT_THAT(o.out, HasSubstr("\n| pile-27 | 27 | "));
  EXPECT_THAT(oba_cli_test::slurp(kScratch / "bench" / "bench.csv"), HasSubstr("\npile-27,27,27,"));
}

TEST(BenchPile, WritesTheSceneFileThatRunTakes) {
  const fs::path scene = kScratch / "pile-250.json";
  const Output o = oba("bench pile --cubes 250 --frames 0 --write-scene " + scene.string() + kOut);
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("oba bench: wrote pile-250 to " + scene.string() + "\n"));
  const Output valid = oba("validate " + scene.string());
  EXPECT_EQ(valid.code, 0) << valid.err;
  EXPECT_EQ(valid.out, scene.string() + ": valid (255 bodies)\n");
  const Output run = oba("run " + scene.string() + " -q --frames 1 --out " + (kScratch / "run").string());
  EXPECT_EQ(run.code, 0) << run.err;
  // Unwritable: the job fails (exit 1), before any frame.
  const Output unwritable = oba("bench pile --cubes 5 --write-scene " + (kScratch / "none" / "p.json").string() + kOut);
  EXPECT_EQ(unwritable.code, 1);
  EXPECT_THAT(unwritable.err, HasSubstr("oba bench: --write-scene " + (kScratch / "none" / "p.json").string() + ": "));
}

TEST(BenchPile, RefusesCubesItCannotUse) {
  Output o = oba("bench pile" + kOut);
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "oba bench: pile is generated: give its number of cubes, --cubes N\n");
  for (const char* bad : {"0", "99996", "2.5", "abc"}) {
    o = oba(std::string("bench pile --cubes ") + bad + kOut);
    EXPECT_EQ(o.code, 2) << bad;
    EXPECT_THAT(o.err, HasSubstr("oba bench: --cubes: expected a whole number from 1 to 99995 (a scene holds at most "
                                 "100000 bodies, the box's 5 among them); got '" +
                                 std::string(bad) + "'\n"));
  }
  EXPECT_EQ(oba("bench pile --cubes -3" + kOut).code, 2);
}

TEST(BenchPile, CubesAndWriteSceneAreForThePileAlone) {
  for (const char* scenes : {"stack", "pile stack", "pile-1000"}) {
    const Output o = oba(std::string("bench ") + scenes + " --cubes 5" + kOut);
    EXPECT_EQ(o.code, 2) << scenes;
    EXPECT_THAT(o.err, HasSubstr("oba bench: --cubes sizes the generated scene pile, not ")) << scenes;
  }
  Output o = oba("bench --all --cubes 5" + kOut);
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("--all excludes --cubes"));
  o = oba("bench stack --write-scene " + (kScratch / "stack.json").string() + kOut);
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("--write-scene requires --cubes"));
  EXPECT_FALSE(fs::exists(kScratch / "stack.json"));
}

}  // namespace
