// oba: optimization-based animation of rigid bodies from the command line.
#include <CLI/CLI.hpp>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"oba: optimization-based animation of rigid bodies (Milenkovic and Schmidl, SIGGRAPH 2001)"};
  app.set_version_flag("--version", "oba 0.1.0");
  app.require_subcommand(1);
  int exit_code = oba::cli::kExitOk;
  oba::cli::add_run_command(app, exit_code);
  oba::cli::add_info_command(app, exit_code);
  oba::cli::add_validate_command(app, exit_code);
  oba::cli::add_contacts_command(app, exit_code);
  oba::cli::add_qp_command(app, exit_code);
  oba::cli::add_view_command(app, exit_code);
  oba::cli::add_render_command(app, exit_code);
  oba::cli::add_bench_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? oba::cli::kExitOk : oba::cli::kExitUsage;
  }
  return exit_code;
}
