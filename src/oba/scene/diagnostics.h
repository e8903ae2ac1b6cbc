// The problems found in one scene file, and the warnings about it, each
// located by a JSON pointer (RFC 6901) or, for text that is not JSON at all,
// by line and column.
//
// The loader does not stop at the first problem: a user fixing a scene wants
// the whole list at once, the way a compiler reports every error of a file.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "oba/scene/scene_warning.h"
#include "oba/util/result.h"

namespace oba::scene {

// One problem, where it is: at a JSON pointer, at a line and column of text
// that is not JSON, or (neither) the file as a whole (missing, too large).
struct Problem {
  std::optional<std::string> pointer;  // RFC 6901; "" is the root
  std::size_t line = 0, column = 0;    // 1-based; 0 when not located in the text
  std::string reason;
};

class Diagnostics {
 public:
  explicit Diagnostics(std::string file) : file_(std::move(file)) {}

  // `<file>:<pointer>: <reason>`; the root pointer is the empty string, shown
  // as "/". Control characters are escaped (\n, \t, \r, \xNN) so that each
  // problem stays on one line.
  void error(std::string_view pointer, std::string_view reason);
  // `<file>:<line>:<column>: <reason>` (both 1-based).
  void error_at(std::size_t line, std::size_t column, std::string_view reason);
  // `<file>: <reason>`: the file as a whole.
  void error_in_file(std::string_view reason);

  // A warning at `pointer` (escaped as errors are): the scene still loads.
  void warning(std::string_view pointer, std::string_view reason);

  bool empty() const { return problems_.empty(); }
  std::size_t count() const { return problems_.size(); }
  const std::vector<Problem>& problems() const { return problems_; }
  // Every problem, one per line, in the order found.
  std::string message() const;
  const std::vector<SceneWarning>& warnings() const { return warnings_; }

  // The problems as an Error: message() and one Diagnostic each (a problem
  // located by line and column has them at the start of its message).
  Error to_error() const;

 private:
  std::string file_;
  std::vector<Problem> problems_;
  std::vector<SceneWarning> warnings_;
};

// `message` (Diagnostics::message()) with one Diagnostic for each of `problems`.
Error error_of(std::string message, const std::vector<Problem>& problems);

// The pointer of a member or element below `parent`, escaping '~' and '/'
// in keys as RFC 6901 requires.
std::string child_pointer(std::string_view parent, std::string_view key);
std::string child_pointer(std::string_view parent, std::size_t index);

}  // namespace oba::scene
