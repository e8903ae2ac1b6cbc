// The sub-commands of the `oba` executable. Each lives in its own file and
// registers itself on the CLI11 application; main.cpp only wires them up.
#pragma once

#include <CLI/CLI.hpp>

namespace oba::cli {

// Exit codes shared by every sub-command (documented in docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      // the job ran but failed (for example a solver error)
  kExitUsage = 2,        // bad command line
  kExitBadInput = 3,     // the scene, mesh or QPS file is invalid
  kExitInterrupted = 130 // stopped by Ctrl-C; outputs are valid up to the last frame
};

void add_run_command(CLI::App& app, int& exit_code);
void add_info_command(CLI::App& app, int& exit_code);
void add_validate_command(CLI::App& app, int& exit_code);
void add_qp_command(CLI::App& app, int& exit_code);
void add_contacts_command(CLI::App& app, int& exit_code);
void add_view_command(CLI::App& app, int& exit_code);
void add_render_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);

}  // namespace oba::cli
