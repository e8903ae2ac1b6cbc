#include "oba/io/csv.h"

#include <array>
#include <charconv>
#include <fstream>
#include <sstream>

namespace oba::csv {

void append_field(std::string& out, std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
    out.append(field);
    return;
  }
  out.push_back('"');
  for (char c : field) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
}

void append_number(std::string& out, double value) {
  // 24 characters hold the longest shortest-round-trip double, "-1.2345678901234567e-308".
  std::array<char, 32> buffer;
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), end);
}

void append_integer(std::string& out, long long value) {
  std::array<char, 24> buffer;
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), end);
}

Result<bool> RecordReader::next(Record& record) {
  size_t used = 0;  // fields of `record` filled so far
  auto field = [&]() -> std::string& {
    if (used == record.fields.size()) record.fields.emplace_back();
    std::string& f = record.fields[used++];
    f.clear();
    return f;
  };
  record.line = line_;
  int line = line_;
  size_t i = pos_;
  std::string* current = &field();
  while (i < text_.size()) {
    const char c = text_[i];
    if (c == '"') {
      if (!current->empty()) return Error{"line " + std::to_string(line) + ": quote inside an unquoted field"};
      // A quoted field runs to the next quote that is not doubled.
      ++i;
      bool closed = false;
      while (i < text_.size()) {
        if (text_[i] == '"') {
          if (i + 1 < text_.size() && text_[i + 1] == '"') {
            current->push_back('"');
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        if (text_[i] == '\n') ++line;
        current->push_back(text_[i++]);
      }
      if (!closed) break;  // cut inside quotes: an unfinished record
      if (i < text_.size() && text_[i] != ',' && text_[i] != '\n' && text_[i] != '\r') {
        return Error{"line " + std::to_string(line) + ": text after a closing quote"};
      }
      continue;
    }
    if (c == ',') {
      current = &field();
    } else if (c == '\n') {
      record.fields.resize(used);
      pos_ = i + 1;
      line_ = line + 1;
      return true;
    } else if (c == '\r' && i + 1 < text_.size() && text_[i + 1] == '\n') {
      // CRLF, as a spreadsheet may save the file: the CR belongs to the line end.
    } else {
      current->push_back(c);
    }
    ++i;
  }
  // The end of the text, or an unfinished record: nothing more to read.
  pos_ = text_.size();
  return false;
}

Result<double> parse_number(std::string_view field) {
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc() || ptr != end || field.empty()) {
    // Built by appending: GCC 12 -O3 warns falsely (-Wrestrict) on "'" + std::string.
    std::string message = "'";
    message.append(field).append("' is not a number");
    return Error{std::move(message)};
  }
  return value;
}

Result<std::string> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{"cannot open " + path.string()};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{"cannot read " + path.string()};
  return text.str();
}

}  // namespace oba::csv
