// oba::Simulation (api/simulation.h): stepping, reading back, checked
// writes, checkpoints and the outputs, against the frame loop's own results.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "oba/oba.h"

namespace oba {
namespace {

using ::testing::HasSubstr;

// A floor and a column of `n` cubes dropped from a little above it.
Scene column(int n) {
  Scene scene;
  const MaterialId wood = scene.add_material({.name = "wood"}).value();
  const ShapeId slab = scene.add_shape(ShapeDef::box({1, 1, 0.1})).value();
  const ShapeId cube = scene.add_shape(ShapeDef::box({0.05, 0.05, 0.05})).value();
  BodyDef floor{.name = "floor", .kind = BodyKind::kStatic, .shape = slab, .material = wood};
  floor.pose.position = {0, 0, -0.1};
  EXPECT_TRUE(scene.add_body(floor).ok());
  for (int i = 0; i < n; ++i) {
    BodyDef b{.name = "cube" + std::to_string(i), .shape = cube, .material = wood};
    b.pose.position = {0.01 * i, 0, 0.06 + 0.12 * i};
    EXPECT_TRUE(scene.add_body(b).ok());
  }
  return scene;
}

Simulation simulation_of(const Scene& scene) {
  Result<Simulation> sim = Simulation::create(scene);
  EXPECT_TRUE(sim.ok()) << (sim.ok() ? "" : sim.error());
  return std::move(sim).value();
}

TEST(SimulationApi, AFallingCubeFollowsFreeFlightUntilItLands) {
  Scene scene = column(0);
  BodyDef high{.name = "cube", .shape = ShapeId{1}, .material = MaterialId{0}};
  high.pose.position = {0, 0, 1.0};
  const BodyId cube = scene.add_body(high).value();
  Simulation sim = simulation_of(scene);
  Result<FrameStats> last = sim.step(3);
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(last.value().frame, 3);
  EXPECT_EQ(sim.frame(), 3);
  EXPECT_NEAR(sim.time(), 0.1, 1e-12);
  // Free flight: z = z0 - g t²/2, v = -g t.
  EXPECT_NEAR(sim.body(cube).value().position.z(), 1.0 - 0.5 * 10.0 * 0.01, 1e-9);
  EXPECT_NEAR(sim.body(cube).value().velocity.z(), -1.0, 1e-9);
  EXPECT_TRUE(sim.contacts().empty());
  // Landed, it rests on its four corners, within the contact tolerance of the floor.
  ASSERT_TRUE(sim.step(60).ok());
  const BodyState rest = sim.body(cube).value();
  EXPECT_GE(rest.position.z(), 0.05 - 1e-6);
  EXPECT_LE(rest.position.z(), 0.05 + 5e-3);
  EXPECT_NEAR(rest.velocity.norm(), 0.0, 1e-6);
  EXPECT_EQ(sim.contacts().size(), 4u);
  for (const ContactPoint& c : sim.contacts()) EXPECT_NEAR(c.normal.z(), 1.0, 1e-9);
  EXPECT_EQ(sim.stats().contacts, 4);
  EXPECT_EQ(sim.body_kind(BodyId{0}).value(), BodyKind::kStatic);
  EXPECT_NEAR(sim.mass(cube).value(), 800.0 * 0.001, 1e-12);
}

TEST(SimulationApi, BadCallsComeBackAsErrors) {
  Simulation sim = simulation_of(column(2));
  EXPECT_THAT(sim.body(BodyId{9}).error(), HasSubstr("no body has id 9"));
  EXPECT_FALSE(sim.step(-1).ok());
  EXPECT_EQ(sim.body_name(BodyId{-1}), "");
  EXPECT_FALSE(sim.write_animation().ok());
  EXPECT_THAT(sim.restore("not a checkpoint").error(), HasSubstr("not a checkpoint: "));
  EXPECT_FALSE(sim.load_checkpoint("/no/such/checkpoint").ok());
}

TEST(SimulationApi, WritesAreCheckedAsAScenesStartIs) {
  Simulation sim = simulation_of(column(2));
  const std::uint64_t before = sim.state_hash();
  std::vector<BodyState> states = sim.bodies();
  // A static body keeps its state.
  states[0].position.z() += 1.0;
  EXPECT_THAT(sim.set_bodies(states).error(), HasSubstr("body 'floor' is static"));
  // Two cubes in one place.
  states = sim.bodies();
  states[2].position = states[1].position;
  EXPECT_THAT(sim.set_bodies(states).error(), HasSubstr("would overlap"));
  // Not a unit quaternion, not finite, not one state per body.
  states = sim.bodies();
  states[1].orientation = Quat(2, 0, 0, 0);
  EXPECT_THAT(sim.set_bodies(states).error(), HasSubstr("not a unit quaternion"));
  states = sim.bodies();
  states[1].velocity.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(sim.set_bodies(states).error(), HasSubstr("must be finite"));
  EXPECT_FALSE(sim.set_bodies(std::span<const BodyState>(states).first(2)).ok());
  // None of them changed anything.
  EXPECT_EQ(sim.state_hash(), before);
  // A state read and written back keeps its bits.
  ASSERT_TRUE(sim.set_bodies(sim.bodies()).ok());
  EXPECT_EQ(sim.state_hash(), before);
  // A velocity written is the velocity read.
  BodyState top = sim.body(BodyId{2}).value();
  top.velocity = {0.5, 0, 0};
  ASSERT_TRUE(sim.set_body(BodyId{2}, top).ok());
  EXPECT_NEAR((sim.body(BodyId{2}).value().velocity - Vec3(0.5, 0, 0)).norm(), 0.0, 1e-15);
}

TEST(SimulationApi, ARestoreIsCheckedAsAWrittenStateIs) {
  Simulation sim = simulation_of(column(2));
  ASSERT_TRUE(sim.step(3).ok());
  const std::uint64_t before = sim.state_hash();
  const std::string good = sim.checkpoint();
  // The floor moved to x = 1 (the first number of body 0's row), a time
  // that is not finite.
  std::string moved = good;
  const size_t x = moved.find("\n0 ") + 3;
  moved.replace(x, moved.find(' ', x) - x, "0x1p+0");
  EXPECT_THAT(sim.restore(moved).error(), HasSubstr("checkpoint:/bodies/0: body 'floor' is static: the checkpoint moves it"));
  std::string timeless = good;
  const size_t time = timeless.find("time ");
  timeless.replace(time, timeless.find('\n', time) - time, "time nan");
  EXPECT_THAT(sim.restore(timeless).error(), HasSubstr("T finite"));
  EXPECT_EQ(sim.state_hash(), before);
  EXPECT_TRUE(sim.restore(good).ok());
}

TEST(SimulationApi, ARefusedResumeLeavesTheSimulationAsItWas) {
  Simulation sim = simulation_of(column(2));
  ASSERT_TRUE(sim.step(4).ok());
  const std::string checkpoint = sim.checkpoint();
  ASSERT_TRUE(sim.step(2).ok());
  const std::uint64_t before = sim.state_hash();
  EXPECT_FALSE(sim.resume_recording("/no/such/folder", checkpoint).ok());
  EXPECT_EQ(sim.frame(), 6);
  EXPECT_EQ(sim.state_hash(), before);
  EXPECT_TRUE(sim.recorded_files().empty());
  EXPECT_FALSE(sim.record("").ok());
  EXPECT_THAT(sim.save_checkpoint("").error(), HasSubstr("no checkpoint file given"));
}

TEST(SimulationApi, ACheckpointRoundTripIsBitIdentical) {
  const Scene scene = column(3);
  Simulation a = simulation_of(scene);
  ASSERT_TRUE(a.step(10).ok());
  const std::string checkpoint = a.checkpoint();
  ASSERT_TRUE(a.step(20).ok());

  Simulation b = simulation_of(scene);
  ASSERT_TRUE(b.restore(checkpoint).ok());
  EXPECT_EQ(b.frame(), 10);
  ASSERT_TRUE(b.step(20).ok());
  EXPECT_EQ(b.state_hash(), a.state_hash());

  // Through a file, and back to the start.
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "oba_api_checkpoint.txt";
  ASSERT_TRUE(a.save_checkpoint(file).ok());
  Simulation c = simulation_of(scene);
  ASSERT_TRUE(c.load_checkpoint(file).ok());
  EXPECT_EQ(c.state_hash(), a.state_hash());
  std::filesystem::remove(file);
  Simulation fresh = simulation_of(scene);
  ASSERT_TRUE(a.reset().ok());
  EXPECT_EQ(a.frame(), 0);
  ASSERT_TRUE(a.step(5).ok());
  ASSERT_TRUE(fresh.step(5).ok());
  EXPECT_EQ(a.state_hash(), fresh.state_hash());
}

TEST(SimulationApi, RecordWritesTheOutputsOfARun) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "oba_api_record";
  std::filesystem::remove_all(dir);
  {
    Simulation sim = simulation_of(column(2));
    ASSERT_TRUE(sim.record(dir, true).ok());
    EXPECT_FALSE(sim.record(dir).ok());  // once
    ASSERT_TRUE(sim.step(4).ok());
    // Only a checkpoint of the frame reached: the files hold each frame once.
    Simulation other = simulation_of(column(2));
    EXPECT_THAT(sim.restore(other.checkpoint()).error(), HasSubstr("cannot go from frame 4 to frame 0"));
  }  // the animation is written when the simulation goes
  for (const char* f : {"animation.glb", "trajectory.csv", "stats.csv", "contacts.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  std::ifstream stats(dir / "stats.csv");
  int lines = 0;
  for (std::string line; std::getline(stats, line);) ++lines;
  EXPECT_EQ(lines, 1 + 4);  // the header and a row a frame
  std::filesystem::remove_all(dir);
}

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(SimulationApi, AResumedRecordingIsTheRunThatNeverStopped) {
  const std::filesystem::path tmp = std::filesystem::temp_directory_path();
  const std::filesystem::path whole = tmp / "oba_api_whole", cut = tmp / "oba_api_cut";
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(cut);
  const Scene scene = column(3);
  std::uint64_t hash = 0;
  {
    Simulation a = simulation_of(scene);
    ASSERT_TRUE(a.record(whole, true).ok());
    ASSERT_TRUE(a.step(6).ok());
    (void)a.checkpoint();  // as the stopped run took one
    ASSERT_TRUE(a.step(6).ok());
    hash = a.state_hash();
  }
  std::string checkpoint;
  {
    Simulation b = simulation_of(scene);
    ASSERT_TRUE(b.record(cut, true).ok());
    ASSERT_TRUE(b.step(6).ok());
    checkpoint = b.checkpoint();
    ASSERT_TRUE(b.step(3).ok());  // frames past the checkpoint, then the run stops
  }
  Simulation c = simulation_of(scene);
  ASSERT_TRUE(c.resume_recording(cut, checkpoint).ok());
  EXPECT_EQ(c.frame(), 6);
  EXPECT_FALSE(c.resume_recording(cut, checkpoint).ok());  // it records already
  ASSERT_TRUE(c.step(6).ok());
  ASSERT_TRUE(c.stop_recording().ok());
  EXPECT_TRUE(c.recorded_files().empty());
  EXPECT_EQ(c.state_hash(), hash);
  for (const char* f : {"trajectory.csv", "contacts.csv", "animation.glb"}) {
    EXPECT_EQ(file_text(cut / f), file_text(whole / f)) << f;
  }
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(cut);
}

TEST(SimulationApi, TheVersionIsTheProjects) {
  EXPECT_STREQ(version(), OBA_VERSION_STRING);
  EXPECT_EQ(std::to_string(OBA_VERSION_MAJOR) + "." + std::to_string(OBA_VERSION_MINOR) + "." +
                std::to_string(OBA_VERSION_PATCH),
            OBA_VERSION_STRING);
  EXPECT_STRNE(git_commit(), "");
}

}  // namespace
}  // namespace oba
