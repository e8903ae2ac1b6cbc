#include "command_line.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "commands.h"

namespace oba::cli {
namespace {

// Optimal string alignment distance: insertions, deletions, substitutions
// and swaps of two neighbours each cost one.
size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

bool is_option_word(std::string_view w) { return w.size() > 1 && w[0] == '-'; }

std::vector<const CLI::App*> subcommands_of(const CLI::App& app) {
  std::vector<const CLI::App*> subs;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) subs.push_back(s);
  return subs;
}

const CLI::App* subcommand_named(const CLI::App& app, std::string_view word) {
  for (const CLI::App* s : subcommands_of(app))
    if (s->check_name(std::string(word))) return s;
  return nullptr;
}

// The command a line runs ("oba run", "oba qp solve"), found from its words
// from argv[from] on: everything after a leaf command's name belongs to it.
struct Command {
  const CLI::App* app;
  std::string path;    // "oba qp solve"
  std::string parent;  // "oba qp": what CLI::App::help wants
  int first_arg;       // argv index after the command's name
  int stray = -1;      // argv index of a word that is not one of the commands of `app`, if any
};

Command command_of(const CLI::App& app, int argc, const char* const* argv, int from = 1) {
  Command c{&app, app.get_name(), "", from};
  for (int i = from; i < argc && !subcommands_of(*c.app).empty(); ++i) {
    if (is_option_word(argv[i])) continue;
    const CLI::App* sub = subcommand_named(*c.app, argv[i]);
    if (sub == nullptr) {
      c.stray = i;
      break;
    }
    c = Command{sub, c.path + " " + sub->get_name(), c.path, i + 1};
  }
  return c;
}

// "  run        Simulate a scene ..." for each command below `app`.
std::string command_list(const CLI::App& app) {
  std::string list;
  for (const CLI::App* s : subcommands_of(app)) {
    std::string name = s->get_name();
    name.resize(std::max<size_t>(name.size() + 2, 10), ' ');
    list += "  " + name + s->get_description() + "\n";
  }
  return list;
}

// "'oba help qp COMMAND'" for the commands below `c`.
std::string help_hint(const Command& c) {
  const size_t space = c.path.find(' ');
  return "'oba help" + (space == std::string::npos ? "" : c.path.substr(space)) + " COMMAND'";
}

// `word` is not one of the commands of `c`.
int unknown_command(const Command& c, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* s : subcommands_of(*c.app)) names.push_back(s->get_name());
  std::fprintf(stderr, "%s: '%s' is not a command", c.path.c_str(), word.c_str());
  if (const auto near = closest_name(word, names)) std::fprintf(stderr, "; did you mean '%s'?", near->c_str());
  std::fprintf(stderr, "\n\nCommands:\n%s\n%s describes one.\n", command_list(*c.app).c_str(), help_hint(c).c_str());
  return kExitUsage;
}

// The first word of argv after the command's name that looks like an option
// and is none of the command's, with "=value" cut off.
std::optional<std::string> unknown_option(const Command& c, int argc, const char* const* argv) {
  for (int i = c.first_arg; i < argc; ++i) {
    std::string word = argv[i];
    if (word == "--") break;  // the rest are positionals
    if (!is_option_word(word) || word.find_first_not_of("-.0123456789e") == std::string::npos) continue;
    word = word.substr(0, word.find('='));
    const auto options = c.app->get_options();
    if (std::none_of(options.begin(), options.end(), [&](const CLI::Option* o) { return o->check_name(word); }))
      return word;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> closest_name(std::string_view word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  size_t best_distance = 0;
  for (const std::string& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (!best || d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  // A third of the word's letters (at least one, at most two) wrong is a
  // typo; more is another word.
  const size_t letters = word.size() - std::min(word.find_first_not_of('-'), word.size());
  const size_t allowed = std::clamp<size_t>(letters / 3, 1, 2);
  if (!best || best_distance > allowed) return std::nullopt;
  return best;
}

std::optional<int> check_command_words(const CLI::App& app, int argc, const char* const* argv) {
  const Command c = command_of(app, argc, argv);
  if (c.stray < 0) return std::nullopt;
  if (c.app != &app || std::string_view(argv[c.stray]) != "help") return unknown_command(c, argv[c.stray]);
  // `oba help [COMMAND...]`: the words after it name the command to describe.
  const Command described = command_of(app, argc, argv, c.stray + 1);
  if (described.stray >= 0) return unknown_command(described, argv[described.stray]);
  std::cout << described.app->help(described.parent);
  return kExitOk;
}

int report_parse_error(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv) {
  if (error.get_exit_code() == 0) {
    app.exit(error);  // --help, --version
    return kExitOk;
  }
  const Command c = command_of(app, argc, argv);
  // An unknown option is the likeliest cause of any error, and CLI11 may
  // report another one first (a missing command or scene).
  if (const auto word = unknown_option(c, argc, argv)) {
    std::vector<std::string> names;
    for (const CLI::Option* o : c.app->get_options())
      for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
    std::fprintf(stderr, "%s: unknown option %s", c.path.c_str(), word->c_str());
    if (const auto near = closest_name(*word, names)) std::fprintf(stderr, "; did you mean %s?", near->c_str());
    std::fprintf(stderr, "\n'%s --help' lists the options.\n", c.path.c_str());
    return kExitUsage;
  }
  if (dynamic_cast<const CLI::RequiredError*>(&error) != nullptr && !subcommands_of(*c.app).empty()) {
    std::fprintf(stderr, "%s: give a command:\n%s\n%s describes one.\n", c.path.c_str(), command_list(*c.app).c_str(),
                 help_hint(c).c_str());
    return kExitUsage;
  }
  std::fprintf(stderr, "%s: %s\n'%s --help' lists the options.\n", c.path.c_str(), error.what(), c.path.c_str());
  return kExitUsage;
}

}  // namespace oba::cli
