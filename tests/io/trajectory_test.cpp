#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <fstream>
#include <random>
#include <sstream>

#include "oba/io/trajectory_reader.h"
#include "oba/io/trajectory_writer.h"
#include "test_world.h"

namespace oba {
namespace {

void expect_bits(double actual, double expected, const std::string& what) {
  EXPECT_EQ(std::bit_cast<uint64_t>(actual), std::bit_cast<uint64_t>(expected))
      << what << ": " << actual << " vs " << expected;
}

void expect_bits(const Vec3& actual, const Vec3& expected, const std::string& what) {
  for (int k = 0; k < 3; ++k) expect_bits(actual[k], expected[k], what + "[" + std::to_string(k) + "]");
}

// Writes frames 0..frames-1 of the test motion; returns the worlds written.
std::vector<World> write_run(const std::filesystem::path& path, int frames) {
  const World start = test::make_test_world();
  World world = start;
  std::vector<World> written;
  Result<TrajectoryWriter> writer = TrajectoryWriter::create(path, world);
  EXPECT_TRUE(writer.ok()) << writer.error();
  for (int f = 0; f < frames; ++f) {
    test::move_to_frame(world, start, f);
    Result<size_t> w = writer.value().write_frame(world);
    EXPECT_TRUE(w.ok()) << w.error();
    written.push_back(world);
  }
  return written;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Trajectory, RoundTripsBitForBit) {
  const std::filesystem::path path = test::fresh_dir("trajectory") / "trajectory.csv";
  const std::vector<World> worlds = write_run(path, 13);

  Result<Trajectory> read = read_trajectory(path);
  ASSERT_TRUE(read.ok()) << read.error();
  const Trajectory& t = read.value();
  ASSERT_EQ(t.frames.size(), worlds.size());
  ASSERT_EQ(t.body_count, worlds[0].bodies.size());
  ASSERT_EQ(t.names.size(), worlds[0].bodies.size());
  for (size_t i = 0; i < t.names.size(); ++i) EXPECT_EQ(t.names[i], worlds[0].bodies[i].name);
  for (size_t f = 0; f < worlds.size(); ++f) {
    EXPECT_EQ(t.frames[f].frame, worlds[f].frame);
    expect_bits(t.frames[f].time, worlds[f].time, "time");
    for (size_t i = 0; i < t.names.size(); ++i) {
      const Body& b = worlds[f].bodies[i];
      const BodySample& s = t.frames[f].bodies[i];
      const std::string at = "frame " + std::to_string(f) + " body " + std::to_string(i) + " ";
      expect_bits(s.x, b.x, at + "x");
      expect_bits(s.q.coeffs().x(), b.q.x(), at + "qx");
      expect_bits(s.q.coeffs().y(), b.q.y(), at + "qy");
      expect_bits(s.q.coeffs().z(), b.q.z(), at + "qz");
      expect_bits(s.q.coeffs().w(), b.q.w(), at + "qw");
      expect_bits(s.v, b.velocity(), at + "v");
      expect_bits(s.omega, b.angular_velocity(), at + "omega");
      expect_bits(s.p, b.p, at + "p");
      expect_bits(s.l, b.l, at + "l");
    }
  }
}

TEST(Trajectory, CutAnywhereReadsBackToTheLastCompleteFrame) {
  const std::filesystem::path dir = test::fresh_dir("trajectory_cut");
  const std::filesystem::path full = dir / "full.csv";
  const int frames = 2;
  write_run(full, frames);
  const std::string text = slurp(full);
  const size_t bodies = test::make_test_world().bodies.size();

  // The byte offset at which each frame ends: after its last row's line feed.
  std::vector<size_t> frame_end;
  size_t lines = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    // Body names hold no line feed in the test world, so every '\n' ends a row.
    if (text[i] != '\n') continue;
    ++lines;
    if (lines >= 2 && (lines - 2) % bodies == 0) frame_end.push_back(i + 1);
  }
  ASSERT_EQ(frame_end.size(), static_cast<size_t>(frames) + 1);  // the header, then each frame

  // Every cut from the end of the header: each byte of every row, a quoted
  // name's inside included.
  for (size_t length = frame_end[0]; length <= text.size(); ++length) {
    Result<Trajectory> read = parse_trajectory(std::string_view(text).substr(0, length));
    ASSERT_TRUE(read.ok()) << "cut at " << length << ": " << read.error();
    const size_t complete = static_cast<size_t>(std::upper_bound(frame_end.begin(), frame_end.end(), length) -
                                                frame_end.begin()) - 1;
    ASSERT_EQ(read.value().frames.size(), complete) << "cut at " << length;
    EXPECT_EQ(read.value().body_count, bodies);
    EXPECT_EQ(read.value().names.size(), complete > 0 ? bodies : 0) << "cut at " << length;
  }
  // Cut inside the header, the file is not a trajectory yet.
  EXPECT_FALSE(parse_trajectory(std::string_view(text).substr(0, 10)).ok());
  // The same cut on disk, as an interrupted run leaves it.
  const std::filesystem::path cut = dir / "cut.csv";
  std::ofstream(cut, std::ios::binary).write(text.data(), static_cast<std::streamsize>(frame_end[1] + 5));
  Result<Trajectory> read = read_trajectory(cut);
  ASSERT_TRUE(read.ok()) << read.error();
  EXPECT_EQ(read.value().frames.size(), 1u);
}

TEST(Trajectory, ReportsMalformedRowsWithTheirLine) {
  const std::filesystem::path dir = test::fresh_dir("trajectory_bad");
  const std::filesystem::path path = dir / "t.csv";
  write_run(path, 2);
  const std::string text = slurp(path);
  const size_t bodies = test::make_test_world().bodies.size();

  auto error_of = [&](const std::string& changed) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << changed;
    Result<Trajectory> read = read_trajectory(path);
    EXPECT_FALSE(read.ok());
    return read.ok() ? std::string() : read.error();
  };
  // The first x of frame 0 (line 3) made not a number.
  std::string bad_number = text;
  const size_t line3 = bad_number.find('\n', bad_number.find('\n') + 1) + 1;
  const size_t x_at = bad_number.find(",floor,", line3) + 7;
  bad_number.insert(x_at, "x");
  EXPECT_NE(error_of(bad_number).find("line 3: column x"), std::string::npos) << error_of(bad_number);

  std::string other_magic = text;
  other_magic.replace(0, 1, "!");
  EXPECT_NE(error_of(other_magic).find("line 1"), std::string::npos);

  // Frame 1 starting before frame 0 has all its rows.
  std::string short_frame = text;
  size_t row = line3;
  for (size_t i = 0; i + 1 < bodies; ++i) row = short_frame.find('\n', row) + 1;
  const size_t end = short_frame.find('\n', row) + 1;
  short_frame.erase(row, end - row);
  EXPECT_NE(error_of(short_frame).find("starts before frame 0"), std::string::npos) << error_of(short_frame);

  EXPECT_FALSE(read_trajectory(dir / "missing.csv").ok());

  // A header claiming more bodies than any memory holds: the reader must not
  // make room for them up front. Followed by two frames of 6 bodies, it is
  // wrong; followed by nothing, it is a run that has not finished a frame.
  std::string huge = text;
  huge.replace(huge.find("bodies=") + 7, std::to_string(bodies).size(), "999999999999");
  const Result<Trajectory> claimed = parse_trajectory(huge);
  ASSERT_FALSE(claimed.ok());
  EXPECT_NE(claimed.error().find("999999999999 bodies"), std::string::npos) << claimed.error();
  const Result<Trajectory> header_only = parse_trajectory(huge.substr(0, huge.find('\n', huge.find('\n') + 1) + 1));
  ASSERT_TRUE(header_only.ok()) << header_only.error();
  EXPECT_TRUE(header_only.value().frames.empty());
  EXPECT_EQ(header_only.value().body_count, 999999999999u);
}

TEST(Trajectory, MutatedFilesNeverCrashTheReader) {
  // Resuming reads a file the user may have edited: any bytes must give a
  // trajectory or an error, never a crash (ASan and UBSan watch in CI).
  const std::filesystem::path path = test::fresh_dir("trajectory_fuzz") / "t.csv";
  write_run(path, 2);
  const std::string text = slurp(path);
  std::mt19937 rng(11);
  const std::string alphabet = "0123456789,\"\n\r.-e#xnai ";
  int accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string mutated = text;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % mutated.size();
      switch (rng() % 3) {
        case 0: mutated[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: mutated.erase(at, 1 + rng() % 8); break;
        default: mutated.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
      }
      if (mutated.empty()) mutated = "\n";
    }
    const Result<Trajectory> read = parse_trajectory(mutated);
    if (read.ok()) {
      ++accepted;
      for (const TrajectoryFrame& f : read.value().frames) ASSERT_EQ(f.bodies.size(), read.value().body_count);
    }
  }
  // Some mutations only change a digit and still read; most break something.
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, 3000);
}

TEST(Trajectory, RejectsAWorldWithOtherBodies) {
  const std::filesystem::path path = test::fresh_dir("trajectory_bodies") / "t.csv";
  World world = test::make_test_world();
  Result<TrajectoryWriter> writer = TrajectoryWriter::create(path, world);
  ASSERT_TRUE(writer.ok()) << writer.error();
  world.bodies.pop_back();
  EXPECT_FALSE(writer.value().write_frame(world).ok());
}

}  // namespace
}  // namespace oba
