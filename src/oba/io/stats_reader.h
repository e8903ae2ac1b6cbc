// Reads a statistics CSV back (tests, scripts that summarise a run).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "oba/util/result.h"

namespace oba {

struct StatsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // one per frame, one value per column

  // The index of the column called `name`, or -1.
  int column(const std::string& name) const;
};

// The header and every complete row: an unfinished last line (a run stopped
// mid-write) is left out; a complete row with the wrong number of fields or a
// field that is not a number is an error naming the line.
Result<StatsTable> read_stats(const std::filesystem::path& path);

// The same for the text of a statistics file.
Result<StatsTable> parse_stats(std::string_view text);

}  // namespace oba
