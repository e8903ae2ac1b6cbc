// RunOutputs, the output folder of `oba run` and of the Python module: the
// files it starts, streams and names, the stale contacts.csv it removes and
// the contact rows a resume keeps.
#include "oba/io/run_outputs.h"

#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <string>
#include <vector>

#include "oba/io/stats_reader.h"
#include "oba/io/trajectory_reader.h"
#include "test_world.h"

namespace oba {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::string_view, 2> kColumns = {"frame", "time"};

TEST(RunOutputs, StreamsEveryFrameAndWritesTheAnimation) {
  const fs::path dir = test::fresh_dir("run_outputs") / "new" / "folder";  // created
  World world = test::make_test_world();
  const World start = world;
  auto out = RunOutputs::create(dir, world, kColumns, true);
  ASSERT_TRUE(out.ok()) << out.error();
  collision::Contact c;
  c.body_a = 1, c.body_b = 2;
  c.point = Vec3(0.5, 0.25, 1.0);
  for (int f = 1; f <= 3; ++f) {
    test::move_to_frame(world, start, f);
    const std::array<double, 2> row = {static_cast<double>(f), world.time};
    ASSERT_TRUE(out.value().add_frame(world, row, std::span(&c, f == 3 ? 1 : 0)).ok());
  }
  ASSERT_TRUE(out.value().write_glb().ok());
  EXPECT_EQ(out.value().file_names(),
            (std::vector<std::string>{"animation.glb", "trajectory.csv", "stats.csv", "contacts.csv"}));

  const auto trajectory = read_trajectory(dir / "trajectory.csv");
  ASSERT_TRUE(trajectory.ok()) << trajectory.error();
  ASSERT_EQ(trajectory.value().frames.size(), 4u);  // frames 0 to 3
  EXPECT_EQ(trajectory.value().frames[3].bodies[1].x, world.bodies[1].x);
  const auto stats = read_stats(dir / "stats.csv");
  ASSERT_TRUE(stats.ok()) << stats.error();
  EXPECT_EQ(stats.value().rows.size(), 3u);
  std::ifstream contacts(dir / "contacts.csv");
  std::string header, row, none;
  std::getline(contacts, header);
  std::getline(contacts, row);
  EXPECT_EQ(header, "frame,body_a,body_b,px,py,pz,nx,ny,nz");
  EXPECT_EQ(row, "3,cube a,\"cube \"\"b\"\", the second\",0.5,0.25,1,0,0,1");
  EXPECT_FALSE(std::getline(contacts, none));
  EXPECT_GT(fs::file_size(dir / "animation.glb"), 0u);
}

TEST(RunOutputs, WithoutContactsRemovesAStaleFile) {
  const fs::path dir = test::fresh_dir("run_outputs_stale");
  std::ofstream(dir / "contacts.csv") << "frame,body_a,body_b,px,py,pz,nx,ny,nz\n7,a,b,0,0,0,0,0,1\n";
  const World world = test::make_test_world();
  auto out = RunOutputs::create(dir, world, kColumns, false);
  ASSERT_TRUE(out.ok()) << out.error();
  EXPECT_FALSE(fs::exists(dir / "contacts.csv"));
  EXPECT_EQ(out.value().file_names(), (std::vector<std::string>{"animation.glb", "trajectory.csv", "stats.csv"}));
}

// A resume keeps the contact rows up to the checkpoint's frame (the later
// ones are recomputed) and appends to them; it needs the file it continues.
TEST(RunOutputs, ResumeKeepsTheContactRowsUpToTheCheckpoint) {
  const fs::path dir = test::fresh_dir("run_outputs_resume");
  World world = test::make_test_world();
  const World start = world;
  collision::Contact c;
  c.body_a = 1, c.body_b = 2;
  Checkpoint checkpoint;
  {
    auto out = RunOutputs::create(dir, world, kColumns, true);
    ASSERT_TRUE(out.ok()) << out.error();
    for (int f = 1; f <= 3; ++f) {
      test::move_to_frame(world, start, f);
      const std::array<double, 2> row = {static_cast<double>(f), world.time};
      ASSERT_TRUE(out.value().add_frame(world, row, std::span(&c, 1)).ok());
      if (f == 2) checkpoint = capture_checkpoint(world);
    }
  }
  checkpoint.contacts = true;
  World resumed = start;
  auto out = RunOutputs::resume(dir, checkpoint, resumed, kColumns);
  ASSERT_TRUE(out.ok()) << out.error();
  EXPECT_EQ(out.value().file_names().back(), "contacts.csv");
  const std::array<double, 2> row = {3.0, world.time};
  ASSERT_TRUE(out.value().add_frame(world, row, {}).ok());  // frame 3 again, now without contacts
  std::ifstream contacts(dir / "contacts.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(contacts, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_TRUE(lines[1].starts_with("1,") && lines[2].starts_with("2,")) << lines[1] << "\n" << lines[2];
  EXPECT_FALSE(fs::exists(dir / "contacts.csv.resume"));

  fs::remove(dir / "contacts.csv");
  World again = start;
  auto missing = RunOutputs::resume(dir, checkpoint, again, kColumns);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("contacts.csv: cannot open"), std::string::npos) << missing.error();
}

TEST(RunOutputs, AnUnwritableFolderIsAnErrorNamingIt) {
  const fs::path dir = test::fresh_dir("run_outputs_bad");
  std::ofstream(dir / "file") << "";
  const World world = test::make_test_world();
  auto out = RunOutputs::create(dir / "file" / "out", world, kColumns, false);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().find((dir / "file" / "out").string()), std::string::npos) << out.error();
}

}  // namespace
}  // namespace oba
