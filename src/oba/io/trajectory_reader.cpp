#include "oba/io/trajectory_reader.h"

#include <algorithm>
#include <charconv>
#include <string>

#include "oba/io/csv.h"

namespace oba {
namespace {

// The body count from the first line, "# oba-trajectory version=1 bodies=N".
Result<size_t> parse_magic(const csv::Record& record) {
  const std::string& line = record.fields.empty() ? std::string() : record.fields[0];
  const std::string expected =
      std::string(kTrajectoryMagic) + " version=" + std::to_string(kTrajectoryVersion) + " bodies=";
  if (record.fields.size() != 1 || line.rfind(expected, 0) != 0) {
    return Error{"line 1: not an oba trajectory of version " + std::to_string(kTrajectoryVersion) +
                 " (expected '" + expected + "N')"};
  }
  size_t bodies = 0;
  const char* begin = line.data() + expected.size();
  const char* end = line.data() + line.size();
  const auto [ptr, ec] = std::from_chars(begin, end, bodies);
  if (ec != std::errc() || ptr != end) return Error{"line 1: bad body count '" + std::string(begin, end) + "'"};
  return bodies;
}

Result<int> parse_index(const std::string& field) {
  int value = 0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc() || ptr != end || field.empty()) return Error{"'" + field + "' is not an integer"};
  return value;
}

// Parses the numeric columns 4.. of a row into `sample`.
Result<BodySample> parse_sample(const csv::Record& row) {
  double v[19];
  for (size_t k = 0; k < 19; ++k) {
    Result<double> d = csv::parse_number(row.fields[4 + k]);
    if (!d) return Error{"column " + std::string(kTrajectoryColumns[4 + k]) + ": " + d.error()};
    v[k] = d.value();
  }
  BodySample s;
  s.x = Vec3(v[0], v[1], v[2]);
  s.q = Quat(v[3], v[4], v[5], v[6]);
  s.v = Vec3(v[7], v[8], v[9]);
  s.omega = Vec3(v[10], v[11], v[12]);
  s.p = Vec3(v[13], v[14], v[15]);
  s.l = Vec3(v[16], v[17], v[18]);
  return s;
}

}  // namespace

Result<Trajectory> read_trajectory(const std::filesystem::path& path) {
  Result<std::string> text = csv::read_file(path);
  if (!text) return Error{text.error()};
  Result<Trajectory> trajectory = parse_trajectory(text.value());
  if (!trajectory) return Error{path.string() + ": " + trajectory.error()};
  return trajectory;
}

Result<Trajectory> parse_trajectory(std::string_view text) {
  csv::RecordReader reader(text);
  csv::Record row;
  auto next_row = [&]() -> Result<bool> { return reader.next(row); };

  Result<bool> more = next_row();
  if (!more) return Error{more.error()};
  if (!more.value()) return Error{"no trajectory header (the file ends before its first line)"};
  Result<size_t> body_count = parse_magic(row);
  if (!body_count) return Error{body_count.error()};
  const size_t n = body_count.value();
  more = next_row();
  if (!more) return Error{more.error()};
  if (!more.value()) return Error{"no column names (the file ends before its second line)"};
  if (row.fields.size() != kTrajectoryColumns.size() ||
      !std::equal(kTrajectoryColumns.begin(), kTrajectoryColumns.end(), row.fields.begin())) {
    return Error{"line 2: the column names are not those of version " + std::to_string(kTrajectoryVersion)};
  }

  Trajectory trajectory;
  trajectory.body_count = n;
  if (n == 0) return trajectory;
  // Rows come in groups of n, one group per frame, bodies in order; a last
  // group cut short by an interrupted run is dropped. Nothing is sized by n
  // before its rows are there: a damaged header may claim any count.
  TrajectoryFrame frame;
  for (;;) {
    more = next_row();
    if (!more) return Error{more.error()};
    if (!more.value()) {
      if (trajectory.frames.empty()) trajectory.names.clear();  // those of a cut first frame
      return trajectory;
    }
    const size_t i = frame.bodies.size();
    auto at = [&row]() { return "line " + std::to_string(row.line) + ": "; };
    if (row.fields.size() != kTrajectoryColumns.size()) {
      return Error{at() + std::to_string(row.fields.size()) + " fields, expected " +
                   std::to_string(kTrajectoryColumns.size())};
    }
    Result<int> frame_index = parse_index(row.fields[0]);
    Result<double> time = csv::parse_number(row.fields[1]);
    Result<int> body = parse_index(row.fields[2]);
    if (!frame_index) return Error{at() + "frame: " + frame_index.error()};
    if (!time) return Error{at() + "time: " + time.error()};
    if (!body) return Error{at() + "body: " + body.error()};
    if (i == 0) {
      frame.frame = frame_index.value();
      frame.time = time.value();
    } else if (frame_index.value() != frame.frame) {
      return Error{at() + "frame " + row.fields[0] + " starts before frame " + std::to_string(frame.frame) +
                   " has all its " + std::to_string(n) + " bodies"};
    }
    if (body.value() != static_cast<int>(i)) {
      return Error{at() + "body " + row.fields[2] + " where body " + std::to_string(i) + " was expected"};
    }
    if (trajectory.frames.empty()) {
      trajectory.names.push_back(row.fields[3]);
    } else if (row.fields[3] != trajectory.names[i]) {
      return Error{at() + "body " + std::to_string(i) + " is called '" + row.fields[3] + "', earlier '" +
                   trajectory.names[i] + "'"};
    }
    Result<BodySample> sample = parse_sample(row);
    if (!sample) return Error{at() + sample.error()};
    frame.bodies.push_back(sample.value());
    if (frame.bodies.size() == n) {
      trajectory.frames.push_back(std::move(frame));
      frame = TrajectoryFrame{};
      frame.bodies.reserve(n);  // n rows were there once
    }
  }
}

}  // namespace oba
