// Running the built `oba` from a test, as a user would from a shell: its exit
// code and what it printed, standard output and standard error apart; and a
// scratch folder for what the runs write.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

namespace oba_cli_test {

// A folder for a test program's files, `<temp>/<name>_<pid>`: made before
// its tests run and removed after them. Call it once, at namespace scope.
inline std::filesystem::path scratch_folder(const std::string& name) {
  class Scratch : public ::testing::Environment {
   public:
    explicit Scratch(std::filesystem::path dir) : dir_(std::move(dir)) {}
    void SetUp() override { std::filesystem::create_directories(dir_); }
    void TearDown() override { std::filesystem::remove_all(dir_); }

   private:
    std::filesystem::path dir_;
  };
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / (name + "_" + std::to_string(getpid()));
  ::testing::AddGlobalTestEnvironment(new Scratch(dir));
  return dir;
}

struct CommandOutput {
  int code = -1;  // the exit code; -1 when oba did not exit (a signal ended it)
  std::string out, err;
};

// The bytes of a file; empty when it cannot be read.
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs `oba ARGS` with standard input from /dev/null; its two outputs go
// through files in `scratch`, an existing folder.
inline CommandOutput run_oba(const std::string& args, const std::filesystem::path& scratch) {
  const std::filesystem::path out = scratch / "oba.stdout", err = scratch / "oba.stderr";
  const std::string cmd =
      std::string(OBA_EXE) + " " + args + " > " + out.string() + " 2> " + err.string() + " < /dev/null";
  const int status = std::system(cmd.c_str());
  return CommandOutput{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

}  // namespace oba_cli_test
