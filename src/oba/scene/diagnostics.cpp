#include "oba/scene/diagnostics.h"

namespace oba::scene {

void Diagnostics::error(std::string_view pointer, std::string_view reason) {
  std::string line = file_;
  line += ':';
  line += pointer.empty() ? std::string_view("/") : pointer;
  line += ": ";
  line += reason;
  lines_.push_back(std::move(line));
}

void Diagnostics::error_at(std::size_t line, std::size_t column, std::string_view reason) {
  lines_.push_back(file_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + std::string(reason));
}

std::string Diagnostics::message() const {
  std::string all;
  for (const std::string& line : lines_) {
    if (!all.empty()) all += '\n';
    all += line;
  }
  return all;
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
