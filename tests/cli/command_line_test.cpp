// The oba command as a new user meets it: what it says about a mistyped
// command or option, a bad value, `oba help`; that its help and docs/cli.md
// agree; `oba contacts` past a scene's end and its progress; `oba bench`
// without scenes; `oba info --json` and `oba validate --json`; a scene file
// too large to read. Each runs the built executable and checks its exit code
// (docs/cli.md) and what it prints.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_oba.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using oba_cli_test::run_oba;
using oba_cli_test::slurp;
using Output = oba_cli_test::CommandOutput;

const fs::path kScratch = oba_cli_test::scratch_folder("oba_command_line");

Output oba(const std::string& args) { return run_oba(args, kScratch); }

const std::string kScenes = std::string(OBA_SOURCE_DIR) + "/scenes/";

TEST(CommandLine, UnknownCommandIsNamedAndTheCommandsListed) {
  const Output o = oba("frobnicate");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, StartsWith("oba: 'frobnicate' is not a command\n"));
  for (const char* command : {"run", "info", "validate", "contacts", "qp", "view", "render", "bench"})
    EXPECT_THAT(o.err, HasSubstr(std::string("\n  ") + command + " ")) << command;
  EXPECT_THAT(oba("rn scene.json").err, StartsWith("oba: 'rn' is not a command; did you mean 'run'?"));
  EXPECT_THAT(oba("qp slove x.qps").err, StartsWith("oba qp: 'slove' is not a command; did you mean 'solve'?"));
  // No command at all: the list, and the same exit code.
  const Output none = oba("");
  EXPECT_EQ(none.code, 2);
  EXPECT_THAT(none.err, StartsWith("oba: give a command:\n  run "));
}

TEST(CommandLine, HelpPrintsTheHelpWithExitCodes) {
  const Output o = oba("help");
  EXPECT_EQ(o.code, 0);
  EXPECT_THAT(o.out, HasSubstr("Usage: oba [OPTIONS] SUBCOMMAND"));
  EXPECT_THAT(o.out, HasSubstr("Exit codes: 0 success; 1 the job ran but failed; 2 bad command line; 3 invalid input"));
  EXPECT_THAT(o.out, HasSubstr("130 interrupted"));
  EXPECT_EQ(oba("--help").out, o.out);
  const Output run = oba("help run");
  EXPECT_EQ(run.code, 0);
  EXPECT_EQ(run.out, oba("run --help").out);
  EXPECT_THAT(oba("help qp solve").out, HasSubstr("Usage: oba qp solve [OPTIONS] file"));
  EXPECT_EQ(oba("help frobnicate").code, 2);
}

TEST(CommandLine, UsageLinesSayObaNotThePathRun) {
  for (const char* command : {"run", "info", "validate", "contacts", "view", "render", "bench"}) {
    const std::string help = oba(std::string(command) + " --help").out;
    EXPECT_THAT(help, HasSubstr(std::string("Usage: oba ") + command + " ")) << help;
    EXPECT_THAT(help, Not(HasSubstr(OBA_EXE)));
  }
}

TEST(CommandLine, BadNumberSaysWhatWasExpected) {
  const Output o = oba("run " + kScenes + "stack.json --frames abc");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err,
            "oba run: --frames: expected a whole number, 0 or more; got 'abc'\n'oba run --help' lists the options.\n");
  EXPECT_THAT(oba("run " + kScenes + "stack.json --frames 5.5").err, HasSubstr("got '5.5'"));
  EXPECT_THAT(oba("run " + kScenes + "stack.json --v-min -1").err,
              HasSubstr("--v-min: expected a number, 0 or more; got '-1'"));
  EXPECT_THAT(oba("view . --port 70000").err, HasSubstr("--port: expected a whole number from 0 to 65535; got '70000'"));
}

TEST(CommandLine, MisspelledOptionGetsASuggestion) {
  Output o = oba("run " + kScenes + "stack.json --frmes 5");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, StartsWith("oba run: unknown option --frmes; did you mean --frames?\n"));
  EXPECT_THAT(oba("run " + kScenes + "stack.json --frmaes=5").err, HasSubstr("did you mean --frames?"));
  EXPECT_THAT(oba("contacts " + kScenes + "stack.json --frames 5").err,
              StartsWith("oba contacts: unknown option --frames; did you mean --frame?"));
  // Before a missing scene, which CLI11 would report first.
  EXPECT_THAT(oba("contacts --fram 5").err, StartsWith("oba contacts: unknown option --fram; did you mean --frame?"));
  // Nothing close: no guess.
  o = oba("run " + kScenes + "stack.json --banana 5");
  EXPECT_THAT(o.err, StartsWith("oba run: unknown option --banana\n"));
}

// Whether `text` has `option` as a whole word (--frame is not --frames).
bool mentions(const std::string& text, const std::string& option) {
  for (size_t at = text.find(option); at != std::string::npos; at = text.find(option, at + 1)) {
    const char next = at + option.size() < text.size() ? text[at + option.size()] : ' ';
    if (!(std::islower(static_cast<unsigned char>(next)) || next == '-')) return true;
  }
  return false;
}

// The long options a --help lists, each at the start of a line of its own:
// "  --name ..." or "  -x,--name ...". (Read by hand: std::regex trips
// GCC 12's -Wmaybe-uninitialized in the sanitizer build.)
std::vector<std::string> listed_options(const std::string& help) {
  const auto lower = [](char c) { return std::islower(static_cast<unsigned char>(c)) != 0; };
  std::vector<std::string> names;
  std::istringstream lines(help);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  ", 0) != 0) continue;
    std::size_t at = 2;
    // A short form first: "-x,".
    if (line.size() > at + 2 && line[at] == '-' && std::isalnum(static_cast<unsigned char>(line[at + 1])) != 0 &&
        line[at + 2] == ',')
      at += 3;
    if (line.compare(at, 2, "--") != 0 || at + 2 >= line.size() || !lower(line[at + 2])) continue;
    std::size_t end = at + 2;
    while (end < line.size() && (lower(line[end]) || line[end] == '-')) ++end;
    names.push_back(line.substr(at, end - at));
  }
  return names;
}

// The options of every command's --help, in docs/cli.md; the defaults
// asked for in --help.
TEST(CommandLine, EveryOptionOfTheHelpIsInTheDocs) {
  const std::string docs = slurp(std::string(OBA_SOURCE_DIR) + "/docs/cli.md");
  int seen = 0;
  for (const char* command : {"run", "info", "validate", "contacts", "qp solve", "view", "render", "bench"}) {
    const std::string help = oba(std::string(command) + " --help").out;
    for (const std::string& name : listed_options(help)) {
      if (name == "--help") continue;
      ++seen;
      EXPECT_TRUE(mentions(docs, name)) << "oba " << command << " " << name << " is not in docs/cli.md";
    }
  }
  EXPECT_GT(seen, 25);
  EXPECT_THAT(oba("run --help").out, HasSubstr("--glb-every INT:NONNEGATIVE=300"));
  for (const char* code : {"| 0 |", "| 1 |", "| 2 |", "| 3 |", "| 130 |"}) EXPECT_THAT(docs, HasSubstr(code));
}

TEST(Contacts, RefusesAFramePastTheScenesEnd) {
  const Output o = oba("contacts " + kScenes + "pendulum.json --frame 1001");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "oba contacts: --frame 1001 is after the scene's last frame, 1000 (" + kScenes +
                       "pendulum.json: \"frames\": 1000)\n");
  EXPECT_EQ(o.out, "");
}

TEST(Contacts, ShowsProgressOnStandardError) {
  const Output o = oba("contacts " + kScenes + "pendulum.json --frame 4");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("frame 1/4 "));
  EXPECT_THAT(o.err, HasSubstr("frame 4/4 "));
  EXPECT_THAT(o.err, HasSubstr("4 frames in "));
  EXPECT_EQ(nlohmann::json::parse(o.out).at("frame"), 4);
  EXPECT_EQ(oba("contacts " + kScenes + "pendulum.json --frame 4 -q").err, "");
}

TEST(Bench, WithoutScenesAsksForThemOrAll) {
  const Output o = oba("bench");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, StartsWith("oba bench: which scenes? Give names of bundled scenes (stack, cubejam, "));
  EXPECT_THAT(o.err, HasSubstr("or --all for the eight scenes of Table 2 (about "));
  EXPECT_THAT(o.err, HasSubstr(" h on a 2-core machine"));
  EXPECT_EQ(oba("bench --all stack").code, 2);
}

TEST(Bench, SaysWhatItRunsAndShowsProgress) {
  const fs::path dir = kScratch / "bench";
  const Output o = oba("bench pendulum --frames 3 --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, StartsWith("oba bench: pendulum (" + kScenes + "pendulum.json), 3 frames, about 0 s\n"));
  EXPECT_THAT(o.err, HasSubstr("frame 3/3 "));
  EXPECT_THAT(o.err, HasSubstr("3 frames in "));
}

TEST(InfoJson, SettingsMaterialsAndBodiesWithMassProperties) {
  const Output o = oba("info --json " + kScenes + "stack.json");
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("settings").at("frames"), 600);
  EXPECT_EQ(j.at("settings").at("solver").at("objective"), "diameter");
  EXPECT_TRUE(j.at("settings").at("solver").at("hybrid").contains("c_max"));
  ASSERT_FALSE(j.at("materials").empty());
  EXPECT_TRUE(j.at("materials")[0].contains("density"));
  EXPECT_TRUE(j.at("warnings").is_array());
  // The Stack: ten 1 m cubes of 800 kg/m^3 wood (inertia m/6 about each axis)
  // and the static shaft.
  int cubes = 0;
  for (const nlohmann::json& b : j.at("bodies")) {
    if (b.at("kind") != "dynamic") continue;
    ++cubes;
    EXPECT_NEAR(b.at("mass").get<double>(), 800.0, 1e-9) << b;
    EXPECT_NEAR(b.at("inertia")[2][2].get<double>(), 800.0 / 6, 1e-9) << b;
    EXPECT_EQ(b.at("center_of_mass").size(), 3u);
    EXPECT_EQ(b.at("orientation").size(), 4u);
  }
  EXPECT_EQ(cubes, 10);
  EXPECT_EQ(oba("info --json " + kScratch.string() + "/none.json").code, 3);
}

TEST(ValidateJson, ValidFlagAndEveryErrorWithItsPointer) {
  Output o = oba("validate --json " + kScenes + "stack.json");
  ASSERT_EQ(o.code, 0) << o.err;
  nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("valid"), true);
  EXPECT_EQ(j.at("bodies"), 15);
  EXPECT_TRUE(j.at("errors").empty());
  EXPECT_TRUE(j.at("warnings").is_array());

  const fs::path bad = kScratch / "bad.json";
  std::ofstream(bad) << R"({"frames": 60.0, "bodies": 3, "colour": 1})";
  o = oba("validate --json " + bad.string());
  EXPECT_EQ(o.code, 3);
  j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("valid"), false);
  std::set<std::string> pointers;
  for (const nlohmann::json& e : j.at("errors")) pointers.insert(e.at("pointer").get<std::string>());
  EXPECT_EQ(pointers, (std::set<std::string>{"/frames", "/bodies", "/colour"}));
  EXPECT_THAT(o.out, HasSubstr("makes a JSON number a non-integer; write 60"));

  std::ofstream(bad) << "{\n  \"frames\": ]";
  j = nlohmann::json::parse(oba("validate --json " + bad.string()).out);
  ASSERT_EQ(j.at("errors").size(), 1u);
  EXPECT_EQ(j.at("errors")[0].at("line"), 2);
  EXPECT_EQ(j.at("errors")[0].at("column"), 13);
  EXPECT_FALSE(j.at("errors")[0].contains("pointer"));

  j = nlohmann::json::parse(oba("validate --json " + kScratch.string() + "/none.json").out);
  EXPECT_EQ(j.at("errors")[0].at("message"), "no such file");
}

// Two 10 cm cubes, the second `overlap` metres into the first.
std::string overlapping_cubes(double overlap) {
  std::ostringstream json;
  json.precision(17);
  json << R"({"materials": [{"name": "wood"}], "shapes": [{"name": "cube", "type": "box", "half_extents": [0.05, 0.05, 0.05]}],
    "bodies": [{"name": "left", "shape": "cube", "material": "wood", "position": [0, 0, 1]},
               {"name": "right", "shape": "cube", "material": "wood", "position": [)"
       << 0.1 - overlap << R"(, 0, 1]}]})";
  return json.str();
}

TEST(Validate, AnOverlapAtTheStartIsRefusedByValidateAndRunNamingThePairAndTheDepth) {
  const fs::path scene = kScratch / "overlap.json";
  for (const char* depth : {"1e-05", "0.001", "0.004"}) {
    std::ofstream(scene) << overlapping_cubes(std::stod(depth));
    for (const std::string& command : {std::string("validate "), "run -q --frames 1 --out " + (kScratch / "overlap").string() + " "}) {
      const Output o = oba(command + scene.string());
      EXPECT_EQ(o.code, 3) << command << depth;
      EXPECT_THAT(o.err, HasSubstr("overlap.json:/bodies/0: body 'left' overlaps body 'right' (/bodies/1) by " +
                                   std::string(depth) + " m at the start"))
          << command << depth;
    }
  }
  // Touching is not overlapping.
  std::ofstream(scene) << overlapping_cubes(0.0);
  EXPECT_EQ(oba("validate " + scene.string()).code, 0);
}

TEST(Validate, RefusesAHugeSceneFileAtOnce) {
  const fs::path huge = kScratch / "huge.json";
  ASSERT_EQ(std::system(("truncate -s 2G " + huge.string()).c_str()), 0);  // sparse: no disk used
  const auto start = std::chrono::steady_clock::now();
  const Output o = oba("validate " + huge.string());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  EXPECT_EQ(o.code, 3);
  EXPECT_EQ(o.err, huge.string() +
                       ": 2147483648 bytes is more than the 64 MiB a scene file may have (large meshes belong in OBJ "
                       "or STL files)\n");
  fs::remove(huge);
}

}  // namespace
