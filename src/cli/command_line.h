// What `oba` says about a command line it cannot run: an unknown command or
// option with the closest known name, `oba help [COMMAND]`, and CLI11's
// parse errors prefixed with the command they belong to ("oba run: ...")
// and a pointer to its --help. CLI11 alone would say "A subcommand is
// required" for `oba frobnicate` and suggest nothing for `--frmes`.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

namespace oba::cli {

// The candidate closest to `word` by edit distance (a typo: a letter
// missing, added, changed or two swapped), or nothing when none is close
// enough to be a likely typo.
std::optional<std::string> closest_name(std::string_view word, const std::vector<std::string>& candidates);

// Handles the command words before CLI11 parses: `oba help [COMMAND...]`
// prints that help and gives 0; a word that is not a command where one is
// expected (`oba frobnicate`, `oba qp frobnicate`) is reported and gives
// kExitUsage. Nothing when CLI11 should parse the line.
std::optional<int> check_command_words(const CLI::App& app, int argc, const char* const* argv);

// Prints `error`, met while parsing argv, as a user should read it and
// gives the exit code: 0 for --help and --version, kExitUsage otherwise.
int report_parse_error(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv);

}  // namespace oba::cli
