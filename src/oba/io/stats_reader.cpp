#include "oba/io/stats_reader.h"

#include <algorithm>

#include "oba/io/csv.h"

namespace oba {

int StatsTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

Result<StatsTable> read_stats(const std::filesystem::path& path) {
  Result<std::string> text = csv::read_file(path);
  if (!text) return Error{text.error()};
  Result<StatsTable> table = parse_stats(text.value());
  if (!table) return Error{path.string() + ": " + table.error()};
  return table;
}

Result<StatsTable> parse_stats(std::string_view text) {
  csv::RecordReader reader(text);
  csv::Record row;
  Result<bool> more = reader.next(row);
  if (!more) return Error{more.error()};
  if (!more.value()) return Error{"no header line"};

  StatsTable table;
  table.columns = row.fields;
  for (;;) {
    more = reader.next(row);
    if (!more) return Error{more.error()};
    if (!more.value()) return table;
    auto at = [&row]() { return "line " + std::to_string(row.line) + ": "; };
    if (row.fields.size() != table.columns.size()) {
      return Error{at() + std::to_string(row.fields.size()) + " fields, expected " +
                   std::to_string(table.columns.size())};
    }
    std::vector<double> values(row.fields.size());
    for (size_t c = 0; c < row.fields.size(); ++c) {
      Result<double> v = csv::parse_number(row.fields[c]);
      if (!v) return Error{at() + "column " + table.columns[c] + ": " + v.error()};
      values[c] = v.value();
    }
    table.rows.push_back(std::move(values));
  }
}

}  // namespace oba
