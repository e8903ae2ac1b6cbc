#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>

#include "oba/io/stats_reader.h"
#include "oba/io/stats_writer.h"
#include "test_world.h"

namespace oba {
namespace {

constexpr std::array<std::string_view, 4> kColumns = {"frame", "seconds", "contacts", "kinetic energy, J"};

std::vector<std::vector<double>> sample_rows() {
  std::vector<std::vector<double>> rows;
  for (int f = 1; f <= 5; ++f) rows.push_back({double(f), 0.001 * f / 3.0, double(f * f), 1.0 / (f + 0.5)});
  return rows;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Stats, RoundTripsExactlyWithNamedColumns) {
  const std::filesystem::path path = test::fresh_dir("stats") / "stats.csv";
  Result<StatsWriter> writer = StatsWriter::create(path, kColumns);
  ASSERT_TRUE(writer.ok()) << writer.error();
  const auto rows = sample_rows();
  for (const auto& row : rows) {
    Result<size_t> w = writer.value().write_row(row);
    ASSERT_TRUE(w.ok()) << w.error();
  }
  // Integers stay integers and a column name with a comma is quoted.
  const std::string text = slurp(path);
  EXPECT_EQ(text.substr(0, text.find('\n')), "frame,seconds,contacts,\"kinetic energy, J\"");
  EXPECT_EQ(text.substr(text.find('\n') + 1, 2), "1,");

  Result<StatsTable> table = read_stats(path);
  ASSERT_TRUE(table.ok()) << table.error();
  EXPECT_EQ(table.value().columns, std::vector<std::string>(kColumns.begin(), kColumns.end()));
  EXPECT_EQ(table.value().rows, rows);  // exact doubles
  EXPECT_EQ(table.value().column("contacts"), 2);
  EXPECT_EQ(table.value().column("rollbacks"), -1);
}

TEST(Stats, EveryRowIsFlushedAsItIsWritten) {
  const std::filesystem::path path = test::fresh_dir("stats_flush") / "stats.csv";
  Result<StatsWriter> writer = StatsWriter::create(path, std::vector<std::string>{"frame", "qps"});
  ASSERT_TRUE(writer.ok()) << writer.error();
  for (int f = 1; f <= 3; ++f) {
    const std::array<double, 2> row = {double(f), 2.0 * f};
    ASSERT_TRUE(writer.value().write_row(row).ok());
    // Read while the writer is still open, as a user watching a run would.
    Result<StatsTable> table = read_stats(path);
    ASSERT_TRUE(table.ok()) << table.error();
    EXPECT_EQ(table.value().rows.size(), static_cast<size_t>(f));
  }
}

TEST(Stats, CutAnywhereReadsBackItsCompleteRows) {
  const std::filesystem::path dir = test::fresh_dir("stats_cut");
  const std::filesystem::path full = dir / "full.csv";
  {
    Result<StatsWriter> writer = StatsWriter::create(full, kColumns);
    ASSERT_TRUE(writer.ok()) << writer.error();
    for (const auto& row : sample_rows()) ASSERT_TRUE(writer.value().write_row(row).ok());
  }
  const std::string text = slurp(full);
  const size_t header_end = text.find('\n') + 1;
  for (size_t length = header_end; length <= text.size(); ++length) {
    Result<StatsTable> table = parse_stats(std::string_view(text).substr(0, length));
    ASSERT_TRUE(table.ok()) << "cut at " << length << ": " << table.error();
    const size_t complete = static_cast<size_t>(std::count(text.begin(), text.begin() + static_cast<long>(length), '\n')) - 1;
    ASSERT_EQ(table.value().rows.size(), complete) << "cut at " << length;
    for (size_t r = 0; r < complete; ++r) EXPECT_EQ(table.value().rows[r], sample_rows()[r]);
  }
}

TEST(Stats, WrongRowsAreErrors) {
  const std::filesystem::path dir = test::fresh_dir("stats_bad");
  Result<StatsWriter> writer = StatsWriter::create(dir / "s.csv", kColumns);
  ASSERT_TRUE(writer.ok()) << writer.error();
  const std::array<double, 3> short_row = {1, 2, 3};
  EXPECT_FALSE(writer.value().write_row(short_row).ok());
  EXPECT_FALSE(StatsWriter::create(dir / "none.csv", std::vector<std::string>{}).ok());
  EXPECT_FALSE(StatsWriter::create(dir / "missing" / "s.csv", kColumns).ok());

  std::ofstream(dir / "fields.csv") << "a,b\n1,2\n3\n";
  Result<StatsTable> fields = read_stats(dir / "fields.csv");
  ASSERT_FALSE(fields.ok());
  EXPECT_NE(fields.error().find("line 3"), std::string::npos) << fields.error();
  std::ofstream(dir / "text.csv") << "a,b\n1,two\n";
  Result<StatsTable> text = read_stats(dir / "text.csv");
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.error().find("column b"), std::string::npos) << text.error();
}

}  // namespace
}  // namespace oba
