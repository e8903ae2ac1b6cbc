#include "oba/scene/diagnostics.h"

namespace oba::scene {
namespace {

// `text` with control characters written as escapes: keys, names and file
// names come from the user, and a newline in one (JSON allows "\n" in a key)
// must not split a problem over two lines (found by fuzz/scene_fuzzer).
std::string printable(std::string_view text) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (u < 0x20 || u == 0x7f) {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

void Diagnostics::error(std::string_view pointer, std::string_view reason) {
  problems_.push_back(Problem{std::string(pointer), 0, 0, std::string(reason)});
}

void Diagnostics::warning(std::string_view pointer, std::string_view reason) {
  warnings_.push_back({printable(pointer), printable(reason)});
}

void Diagnostics::error_at(std::size_t line, std::size_t column, std::string_view reason) {
  problems_.push_back(Problem{std::nullopt, line, column, std::string(reason)});
}

void Diagnostics::error_in_file(std::string_view reason) {
  problems_.push_back(Problem{std::nullopt, 0, 0, std::string(reason)});
}

std::string Diagnostics::message() const {
  std::string all;
  for (const Problem& p : problems_) {
    std::string line = file_ + ':';
    if (p.pointer) {
      line += p.pointer->empty() ? std::string_view("/") : std::string_view(*p.pointer);
      line += ':';
    } else if (p.line > 0) {
      line += std::to_string(p.line) + ':' + std::to_string(p.column) + ':';
    }
    line += ' ' + p.reason;
    if (!all.empty()) all += '\n';
    all += printable(line);
  }
  return all;
}

Error Diagnostics::to_error() const { return error_of(message(), problems_); }

Error error_of(std::string message, const std::vector<Problem>& problems) {
  std::vector<Diagnostic> list;
  list.reserve(problems.size());
  for (const Problem& p : problems) {
    const std::string at = p.line > 0 ? std::to_string(p.line) + ':' + std::to_string(p.column) + ": " : "";
    list.push_back(Diagnostic{printable(p.pointer.value_or("")), printable(at + p.reason)});
  }
  return Error{std::move(message), std::move(list)};
}

std::string child_pointer(std::string_view parent, std::string_view key) {
  std::string path(parent);
  path += '/';
  for (char c : key) {
    if (c == '~') {
      path += "~0";
    } else if (c == '/') {
      path += "~1";
    } else {
      path += c;
    }
  }
  return path;
}

std::string child_pointer(std::string_view parent, std::size_t index) {
  return std::string(parent) + "/" + std::to_string(index);
}

}  // namespace oba::scene
