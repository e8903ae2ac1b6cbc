// Streams the statistics CSV of `oba run`: one row of numbers per frame under
// a header of column names that the caller chooses (the frame loop's
// FrameStats::kColumns: frame, seconds and the columns of the paper's Table 2).
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "oba/io/stream_file.h"
#include "oba/util/result.h"

namespace oba {

class StatsWriter {
 public:
  // Creates the file and writes the header line.
  static Result<StatsWriter> create(const std::filesystem::path& path, std::span<const std::string_view> columns);
  static Result<StatsWriter> create(const std::filesystem::path& path, const std::vector<std::string>& columns);

  // Appends one row, flushed at once. Fails when `values` does not have one
  // number per column. Integers are written without a decimal point.
  Result<size_t> write_row(std::span<const double> values);

 private:
  StatsWriter(StreamFile file, size_t column_count) : file_(std::move(file)), column_count_(column_count) {}

  StreamFile file_;
  size_t column_count_;
  std::string text_;  // the row being written; its capacity is kept between rows
};

}  // namespace oba
