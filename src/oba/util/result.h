// Result<T>: a value or an error, for builders and loaders whose failures
// are the user's input, not the program's bugs (errors are reported, never
// thrown across the library boundary as crashes). Part of the public API
// (docs/library.md).
//
// An error has a message, one problem per line, and the same problems as
// data: each a Diagnostic with the place it is about, written as a JSON
// pointer into the scene (RFC 6901: "/bodies/3/velocity/2"), the place a
// scene file would have it, whether the scene came from a file or was built
// in code.
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace oba {

struct Diagnostic {
  std::string pointer;  // "" for the scene as a whole or no place in particular
  std::string message;  // one line, without the place
};

struct Error {
  Error(std::string text) : message(std::move(text)) {}
  Error(std::string text, std::vector<Diagnostic> problems)
      : message(std::move(text)), diagnostics(std::move(problems)) {}

  std::string message;                  // every problem, one per line, each with its place
  std::vector<Diagnostic> diagnostics;  // the same problems, one each (may be empty for a single message)
};

// What a call that returns nothing returns on success: Status{Done{}}.
struct Done {};

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}
  Result(Error error) : value_(std::move(error)) {}

  bool ok() const { return std::holds_alternative<T>(value_); }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<T>(value_); }
  const T& value() const& { return std::get<T>(value_); }
  T&& value() && { return std::get<T>(std::move(value_)); }
  const std::string& error() const { return std::get<Error>(value_).message; }
  const std::vector<Diagnostic>& diagnostics() const { return std::get<Error>(value_).diagnostics; }
  const Error& failure() const { return std::get<Error>(value_); }

 private:
  std::variant<T, Error> value_;
};

using Status = Result<Done>;

}  // namespace oba
