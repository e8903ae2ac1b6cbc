#include "oba/io/stats_writer.h"

#include "oba/io/csv.h"

namespace oba {

Result<StatsWriter> StatsWriter::create(const std::filesystem::path& path, std::span<const std::string_view> columns) {
  if (columns.empty()) return Error{path.string() + ": a statistics file needs at least one column"};
  Result<StreamFile> file = StreamFile::create(path);
  if (!file) return Error{file.error()};
  std::string header;
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) header.push_back(',');
    csv::append_field(header, columns[i]);
  }
  header.push_back('\n');
  if (Result<size_t> written = file.value().append(header); !written) return Error{written.error()};
  return StatsWriter(std::move(file).value(), columns.size());
}

Result<StatsWriter> StatsWriter::create(const std::filesystem::path& path, const std::vector<std::string>& columns) {
  const std::vector<std::string_view> views(columns.begin(), columns.end());
  return create(path, std::span<const std::string_view>(views));
}

Result<size_t> StatsWriter::write_row(std::span<const double> values) {
  if (values.size() != column_count_) {
    return Error{file_.path().string() + ": a row of " + std::to_string(values.size()) + " values for " +
                 std::to_string(column_count_) + " columns"};
  }
  text_.clear();
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text_.push_back(',');
    csv::append_number(text_, values[i]);
  }
  text_.push_back('\n');
  return file_.append(text_);
}

}  // namespace oba
