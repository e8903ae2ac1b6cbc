// Checkpoints read back to the same bits, refuse what is not one, and a
// simulation restored from one continues exactly like the one it came from.
#include "oba/io/checkpoint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "oba/sim/frame_loop.h"
#include "test_world.h"

namespace oba {
namespace {

Checkpoint awkward_checkpoint() {
  Checkpoint c;
  c.scene = "/tmp/a scene with spaces/stack.json";
  c.frames_total = 600;
  c.checkpoint_every = 25;
  c.contacts = true;
  c.frame = 75;
  c.time = 75.0 / 30.0;  // not a short decimal
  CheckpointBody b;
  b.x = Vec3(0.1, -1.0 / 3.0, std::numeric_limits<double>::denorm_min());
  b.q = Quat(std::sqrt(0.5), 0, -std::sqrt(0.5), 1e-300);
  b.p = Vec3(1e300, -0.0, 7);
  b.l = Vec3(std::nextafter(1.0, 2.0), 2, 3);
  b.a = Vec3(0, 0, -10);
  b.alpha = Vec3(1e-17, 0, 0);
  b.kinematic_v = Vec3(4, 5, 6);
  b.kinematic_omega = Vec3(-1, -2, -3.5);
  c.bodies = {b, CheckpointBody{}};
  return c;
}

void expect_same_bits(const Vec3& a, const Vec3& b) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(std::signbit(a[i]), std::signbit(b[i]));
  EXPECT_EQ(a, b);
}

TEST(Checkpoint, TextRoundTripsEveryBit) {
  const Checkpoint c = awkward_checkpoint();
  Result<Checkpoint> back = parse_checkpoint(format_checkpoint(c));
  ASSERT_TRUE(back.ok()) << back.error();
  const Checkpoint& d = back.value();
  EXPECT_EQ(d.scene, c.scene);
  EXPECT_EQ(d.frames_total, 600);
  EXPECT_EQ(d.checkpoint_every, 25);
  EXPECT_TRUE(d.contacts);
  EXPECT_EQ(d.frame, 75);
  EXPECT_EQ(d.time, c.time);
  ASSERT_EQ(d.bodies.size(), 2u);
  const CheckpointBody &x = c.bodies[0], &y = d.bodies[0];
  expect_same_bits(x.x, y.x);
  EXPECT_EQ(x.q.coeffs(), y.q.coeffs());
  expect_same_bits(x.p, y.p);
  expect_same_bits(x.l, y.l);
  expect_same_bits(x.a, y.a);
  expect_same_bits(x.alpha, y.alpha);
  expect_same_bits(x.kinematic_v, y.kinematic_v);
  expect_same_bits(x.kinematic_omega, y.kinematic_omega);
}

TEST(Checkpoint, FileIsWrittenAndReadBack) {
  const auto dir = test::fresh_dir("checkpoint_file");
  const Checkpoint c = awkward_checkpoint();
  Result<size_t> w = write_checkpoint(dir / "checkpoint.txt", c);
  ASSERT_TRUE(w.ok()) << w.error();
  Result<Checkpoint> r = read_checkpoint(dir / "checkpoint.txt");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.value().bodies[0].p, c.bodies[0].p);
  EXPECT_FALSE(read_checkpoint(dir / "missing.txt").ok());
}

TEST(Checkpoint, MalformedTextNamesTheLine) {
  std::string text = format_checkpoint(awkward_checkpoint());
  EXPECT_FALSE(parse_checkpoint("").ok());
  EXPECT_FALSE(parse_checkpoint("oba-trajectory\n").ok());
  // Cut inside the bodies: the error says how many bodies were read.
  const std::string cut = text.substr(0, text.find("\n1 "));
  Result<Checkpoint> r = parse_checkpoint(cut);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("ends after 1 of 2 bodies"), std::string::npos) << r.error();
  // A number that is not one.
  std::string bad = text;
  bad.replace(bad.find("0x1.5555555555555p-2"), 3, "zzz");
  EXPECT_FALSE(parse_checkpoint(bad).ok());
  // A non-finite state is refused.
  std::string inf = text;
  inf.replace(inf.find(" 0x1p+2"), 7, " inf");
  EXPECT_FALSE(parse_checkpoint(inf).ok());
  // Whether the run writes contacts.csv is 0 or 1.
  std::string contacts = text;
  contacts.replace(contacts.find("contacts 1"), 10, "contacts 2");
  EXPECT_FALSE(parse_checkpoint(contacts).ok());
}

TEST(Checkpoint, RestoreRefusesAnotherScene) {
  World world = test::make_test_world();
  Checkpoint c = capture_checkpoint(world);
  c.bodies.pop_back();
  const Vec3 before = world.bodies[1].x;
  EXPECT_FALSE(restore_checkpoint(c, world).ok());
  EXPECT_EQ(world.bodies[1].x, before);
}

// The frame loop's whole carried state is in the checkpoint: a fresh world
// and simulation restored at frame 6 compute frames 7..12 bit for bit like
// the original once both drop their caches at the checkpoint.
TEST(Checkpoint, RestoredSimulationContinuesBitForBit) {
  World original = test::make_test_world();
  for (Body& b : original.bodies) {
    if (b.is_dynamic()) b.l = Vec3(0.3, -0.2, 0.1);  // tumbling, so α and l matter
  }
  World copy = original;
  FrameLoop sim(original);
  for (int f = 0; f < 6; ++f) sim.step();
  const Result<Checkpoint> c = parse_checkpoint(format_checkpoint(capture_checkpoint(original)));
  ASSERT_TRUE(c.ok()) << c.error();
  sim.reset_caches();

  FrameLoop resumed(copy);
  ASSERT_TRUE(restore_checkpoint(c.value(), copy).ok());
  for (int f = 0; f < 6; ++f) {
    sim.step();
    resumed.step();
  }
  ASSERT_EQ(copy.frame, original.frame);
  EXPECT_EQ(copy.time, original.time);
  for (size_t i = 0; i < original.bodies.size(); ++i) {
    EXPECT_EQ(copy.bodies[i].x, original.bodies[i].x) << original.bodies[i].name;
    EXPECT_EQ(copy.bodies[i].q.coeffs(), original.bodies[i].q.coeffs()) << original.bodies[i].name;
    EXPECT_EQ(copy.bodies[i].p, original.bodies[i].p) << original.bodies[i].name;
    EXPECT_EQ(copy.bodies[i].l, original.bodies[i].l) << original.bodies[i].name;
  }
}

}  // namespace
}  // namespace oba
