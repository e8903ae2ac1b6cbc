// oba: optimization-based animation of rigid bodies from the command line.
#include <CLI/CLI.hpp>

#include "command_line.h"
#include "commands.h"
#include "oba/api/version.h"

int main(int argc, char** argv) {
  // Named, so that usage lines say `oba` rather than the path it was run by.
  CLI::App app{"oba: optimization-based animation of rigid bodies (Milenkovic and Schmidl, SIGGRAPH 2001)", "oba"};
  // The version and commit of the library linked in (oba/api/version.h).
  app.set_version_flag("--version", std::string("oba ") + oba::version() + " (commit " + oba::git_commit() + ")");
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
  // After the commands, which would inherit it.
  app.footer(
      "'oba help COMMAND' or 'oba COMMAND --help' describes a command (docs/cli.md).\n"
      "Exit codes: 0 success; 1 the job ran but failed; 2 bad command line; 3 invalid input file\n"
      "(scene, mesh, QPS, checkpoint); 130 interrupted (outputs valid up to the last finished frame).");
  if (const auto handled = oba::cli::check_command_words(app, argc, argv)) return *handled;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return oba::cli::report_parse_error(app, e, argc, argv);
  }
  return exit_code;
}
