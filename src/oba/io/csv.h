// The CSV dialect of the trajectory and statistics files (RFC 4180 with LF
// line ends): fields separated by commas, a field quoted with " when it holds
// a comma, a quote or a line break, quotes inside doubled. Numbers are the
// shortest decimal that reads back to the same double (std::to_chars), so a
// file round-trips bit for bit.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "oba/util/result.h"

namespace oba::csv {

void append_field(std::string& out, std::string_view field);
void append_number(std::string& out, double value);
void append_integer(std::string& out, long long value);

// A record with the line of the file it starts on (1-based), for messages.
struct Record {
  std::vector<std::string> fields;
  int line = 0;
};

// Reads the complete records of a text one at a time: those ending in a line
// feed outside quotes. An unfinished last record (a run stopped mid-write) is
// never returned. Each record reuses the storage of the one before, so a
// file of millions of fields costs no allocation per field.
class RecordReader {
 public:
  explicit RecordReader(std::string_view text) : text_(text) {}

  // Reads the next complete record into `record`: true when there was one,
  // false at the end of the text or at an unfinished last record. Fails on
  // a stray quote inside an unquoted field or text after a closing quote.
  Result<bool> next(Record& record);

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
};

// The exact double of a field written by append_number (or any decimal);
// fails on anything else, trailing characters included.
Result<double> parse_number(std::string_view field);

Result<std::string> read_file(const std::filesystem::path& path);

}  // namespace oba::csv
