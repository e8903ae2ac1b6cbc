#include "oba/io/csv.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

namespace oba {
namespace {

// Every complete record of `text`, or the reader's error.
Result<std::vector<csv::Record>> complete_records(std::string_view text) {
  csv::RecordReader reader(text);
  std::vector<csv::Record> records;
  csv::Record record;
  for (;;) {
    Result<bool> more = reader.next(record);
    if (!more) return Error{more.error()};
    if (!more.value()) return records;
    records.push_back(record);
  }
}

TEST(Csv, NumbersReadBackBitForBit) {
  std::mt19937_64 rng(7);
  std::vector<double> values = {0.0, -0.0, 1.0 / 3.0, 1e-308, 5e-324, std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::min(), 0.1, 12.0, -1234567.0,
                                std::numeric_limits<double>::infinity()};
  for (int i = 0; i < 2000; ++i) {
    // Random bit patterns cover every exponent; NaNs are left out (no payload in text).
    const double d = std::bit_cast<double>(rng());
    if (!std::isnan(d)) values.push_back(d);
  }
  for (double v : values) {
    std::string text;
    csv::append_number(text, v);
    EXPECT_LE(text.size(), 24u) << text;
    Result<double> back = csv::parse_number(text);
    ASSERT_TRUE(back.ok()) << back.error();
    EXPECT_EQ(std::bit_cast<uint64_t>(back.value()), std::bit_cast<uint64_t>(v)) << text;
  }
  std::string twelve;
  csv::append_number(twelve, 12.0);
  EXPECT_EQ(twelve, "12");  // counts read as integers
}

TEST(Csv, RejectsWhatIsNotANumber) {
  for (const char* bad : {"", "1.5x", "x", " 1", "1,5", "--1"}) {
    EXPECT_FALSE(csv::parse_number(bad).ok()) << bad;
  }
}

TEST(Csv, QuotedFieldsRoundTrip) {
  const std::vector<std::string> fields = {"plain", "with,comma", "with \"quotes\"", "two\nlines", "", "\""};
  std::string text;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) text.push_back(',');
    csv::append_field(text, fields[i]);
  }
  text += "\nnext,row\n";
  Result<std::vector<csv::Record>> records = complete_records(text);
  ASSERT_TRUE(records.ok()) << records.error();
  ASSERT_EQ(records.value().size(), 2u);
  EXPECT_EQ(records.value()[0].fields, fields);
  EXPECT_EQ(records.value()[1].line, 3);  // the quoted line break counts
}

TEST(Csv, UnfinishedLastRecordIsLeftOut) {
  for (const char* text : {"a,b\nc,d", "a,b\nc,\"d", "a,b\n\"c\nd"}) {
    Result<std::vector<csv::Record>> records = complete_records(text);
    ASSERT_TRUE(records.ok()) << records.error();
    ASSERT_EQ(records.value().size(), 1u) << text;
    EXPECT_EQ(records.value()[0].fields, (std::vector<std::string>{"a", "b"}));
  }
  Result<std::vector<csv::Record>> crlf = complete_records("a,b\r\n");
  ASSERT_TRUE(crlf.ok());
  EXPECT_EQ(crlf.value()[0].fields, (std::vector<std::string>{"a", "b"}));
}

TEST(Csv, StrayQuotesAreErrorsWithTheirLine) {
  Result<std::vector<csv::Record>> inside = complete_records("a,b\nc\"d,e\n");
  ASSERT_FALSE(inside.ok());
  EXPECT_NE(inside.error().find("line 2"), std::string::npos) << inside.error();
  EXPECT_FALSE(complete_records("\"a\"b,c\n").ok());
}

}  // namespace
}  // namespace oba
