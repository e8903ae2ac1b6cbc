// The hybrid of OBA and retroactive detection (section 3.5).
#include <gtest/gtest.h>

#include <cmath>

#include "oba/collision/close_pairs.h"
#include "oba/sim/frame_loop.h"
#include "random_pile.h"
#include "test_world.h"

namespace oba {
namespace {

constexpr double kDt = 1.0 / 30.0;

// A cube of 10 cm fired at 20 m/s along x at a static wall 2 cm thick: it
// would cross the wall in 4 ms, and it travels 67 cm in one frame.
struct ThinWall {
  World world = test::empty_world(Vec3::Zero());
  int cube = -1;
  static constexpr double kSpeed = 20.0;
  static constexpr double kStart = -0.3;  // the cube's centre; the wall's near face is at x = −0.01

  ThinWall() {
    test::add_static_box(world, Vec3(0.01, 1.0, 1.0), Vec3::Zero());
    cube = test::add_box(world, Vec3::Constant(0.05), Vec3(kStart, 0, 0));
    Body& b = world.bodies[static_cast<size_t>(cube)];
    b.p = b.mass * Vec3(kSpeed, 0, 0);
  }
  const Body& body() const { return world.bodies[static_cast<size_t>(cube)]; }
};

TEST(Hybrid, PureOBAWithoutLookAheadLetsAFastCubeThroughAThinWall) {
  // The paper's pure OBA finds close pairs at the current positions only:
  // the cube's target lies wholly beyond the wall, so nothing stops it. This
  // is the limit that section 3.5 addresses.
  ThinWall scene;
  scene.world.settings.solver.look_ahead = false;
  FrameLoop sim(scene.world);
  sim.step();
  EXPECT_NEAR(scene.body().x.x(), ThinWall::kStart + ThinWall::kSpeed * kDt, 1e-12);
  EXPECT_GT(scene.body().x.x(), 0.06);  // wholly on the far side
}

TEST(Hybrid, LookAheadStopsTheCubeAtTheWallAtTheFrameTime) {
  // oba's default pure OBA looks ahead (docs/position-update.md): the cube is
  // stopped touching the wall and bounces at the end of the frame.
  ThinWall scene;
  FrameLoop sim(scene.world);
  sim.step();
  EXPECT_NEAR(scene.body().x.x(), -0.06, 1e-6);
  EXPECT_NEAR(scene.body().velocity().x(), -0.3 * ThinWall::kSpeed, 1e-6);
  EXPECT_TRUE(collision::find_overlaps(scene.world, 1e-6).empty());
}

TEST(Hybrid, OneCollisionPerPairBouncesTheCubeBackWithinTheFrame) {
  ThinWall scene;
  scene.world.settings.solver.hybrid_max_collisions = 1;
  FrameLoop sim(scene.world);
  const FrameStats stats = sim.step();

  // Contact when the cube's face reaches the wall: 0.24 m at 20 m/s.
  const double t_contact = 0.24 / ThinWall::kSpeed;
  ASSERT_EQ(sim.retroactive_detection().collisions().size(), 1u);
  const RetroactiveCollision& c = sim.retroactive_detection().collisions()[0];
  EXPECT_EQ(stats.rd_events, 1);
  // Retroactive detection stops within δ = ½ contact tolerance of contact.
  const double delta = 0.5 * scene.world.settings.solver.contact_tolerance;
  EXPECT_LE(c.time, t_contact);
  EXPECT_GE(c.time, t_contact - delta / ThinWall::kSpeed);
  EXPECT_EQ(c.contacts, 4);  // face on face
  EXPECT_NEAR(c.normal_velocity_before, -ThinWall::kSpeed, 1e-9);
  EXPECT_NEAR(c.normal_velocity_after, 0.3 * ThinWall::kSpeed, 1e-6);

  // It flies back for the rest of the frame at ε v.
  const double x_end = -0.06 - 0.3 * ThinWall::kSpeed * (kDt - t_contact);
  EXPECT_NEAR(scene.body().x.x(), x_end, delta);
  EXPECT_NEAR(scene.body().velocity().x(), -0.3 * ThinWall::kSpeed, 1e-6);
  for (int f = 0; f < 10; ++f) {
    sim.step();
    EXPECT_TRUE(collision::find_overlaps(scene.world, 1e-6).empty());
  }
  EXPECT_LT(scene.body().x.x(), -0.06);
}

TEST(Hybrid, TheRetroactiveBouncesMomentumQpCountsInTheFrameStatistics) {
  // The bounce inside the frame is a momentum QP of retroactive detection;
  // the frame's QP count holds it, as the QP log does.
  ThinWall scene;
  scene.world.settings.solver.hybrid_max_collisions = 1;
  FrameLoop sim(scene.world);
  QpLog log;
  sim.set_qp_log(&log);
  const FrameStats stats = sim.step();
  ASSERT_EQ(stats.rd_events, 1);
  int momentum = 0;
  for (const QpRecord& r : log.records) momentum += r.stage == QpStage::kMomentum ? 1 : 0;
  EXPECT_GE(momentum, 1);
  EXPECT_EQ(stats.qps, static_cast<int>(log.records.size()));
}

// The hybrid with c_max = 1 and v_min = 0.5 m/s, a static wall 1 cm thick
// at x = 0 and a 10 cm cube centred at x (its face at x + 0.05) moving
// towards the wall at `speed`; returns the cube's index.
int add_wall_and_cube(World& w, double x, double speed) {
  w.settings.solver.hybrid_max_collisions = 1;
  w.settings.solver.hybrid_min_velocity = 0.5;
  test::add_static_box(w, Vec3(0.005, 1.0, 1.0), Vec3::Zero());
  const int cube = test::add_box(w, Vec3::Constant(0.05), Vec3(x, 0, 0));
  Body& b = w.bodies[static_cast<size_t>(cube)];
  b.p = b.mass * Vec3(speed, 0, 0);
  return cube;
}

// A cube fired along x at a static wall 1 cm thick, its centre 15 cm from
// the wall's near face, with the Hybrid scene's settings (c_max = 1,
// v_min = 0.5 m/s): whatever the speed, retroactive detection bounces it off
// the wall once, and at no frame does it overlap the wall or reach past it.
TEST(Hybrid, AFastCubeBouncesOffAThinWallAtEverySpeed) {
  for (const double speed : {3.0, 10.0, 30.0}) {
    World w = test::empty_world(Vec3::Zero());
    const int cube = add_wall_and_cube(w, -0.205, speed);
    FrameLoop sim(w);
    int events = 0;
    for (int f = 0; f < 10; ++f) {
      sim.step();
      for (const RetroactiveCollision& c : sim.retroactive_detection().collisions()) {
        ++events;
        EXPECT_NEAR(c.normal_velocity_before, -speed, 1e-9 * speed) << speed << " m/s";
        EXPECT_NEAR(c.normal_velocity_after, 0.3 * speed, 1e-6 * speed) << speed << " m/s";
      }
      const Body& now = w.bodies[static_cast<size_t>(cube)];
      EXPECT_TRUE(collision::find_overlaps(w, 1e-6).empty()) << speed << " m/s, frame " << f;
      EXPECT_LE(now.x.x(), -0.055 + 1e-6) << speed << " m/s, frame " << f;
    }
    EXPECT_EQ(events, 1) << speed << " m/s";
    EXPECT_NEAR(w.bodies[static_cast<size_t>(cube)].velocity().x(), -0.3 * speed, 1e-6 * speed) << speed << " m/s";
  }
}

TEST(Hybrid, ATouchingPairThatApproachesFastIsStillRetroactiveDetections) {
  // The cube rests 0.1 mm from the wall (in contact: closer than δ) and moves
  // into it at 5 m/s. A resting or sliding pair is left to OBA; this one
  // closes faster than v_min, so RD bounces it at once.
  World w = test::empty_world(Vec3::Zero());
  const int cube = add_wall_and_cube(w, -0.0551, 5.0);
  FrameLoop sim(w);
  sim.step();
  const RetroactiveDetection& rd = sim.retroactive_detection();
  ASSERT_EQ(rd.collisions().size(), 1u);
  EXPECT_LT(rd.collisions()[0].time, 1e-4);
  EXPECT_NEAR(rd.collisions()[0].normal_velocity_before, -5.0, 1e-2);  // δ/4 short of contact
  EXPECT_NEAR(rd.collisions()[0].normal_velocity_after, -0.3 * rd.collisions()[0].normal_velocity_before, 1e-6);
  EXPECT_EQ(rd.stats().resting_pairs, 0);
  EXPECT_TRUE(collision::find_overlaps(w, 1e-6).empty());
  EXPECT_LE(w.bodies[static_cast<size_t>(cube)].x.x(), -0.055 + 1e-6);
}

// A cube in a slot between two static walls 2 cm thick, without gravity;
// `clearance` is the gap on each side. drive() has it slide along the slot
// at 1 m/s and spin about the walls' normal at 10 rad/s (the position update
// stops a wedged cube, and RD's work is decided by the frame's start).
struct Slot {
  World world = test::empty_world(Vec3::Zero());
  int cube = -1;
  explicit Slot(double clearance) {
    world.settings.solver.hybrid_max_collisions = 1;
    world.settings.solver.hybrid_min_velocity = 0.5;
    const double wall = 0.05 + clearance + 0.01;  // the walls' centres
    test::add_static_box(world, Vec3(0.01, 1.2, 0.3), Vec3(-wall, 0, 0));
    test::add_static_box(world, Vec3(0.01, 1.2, 0.3), Vec3(wall, 0, 0));
    cube = test::add_box(world, Vec3::Constant(0.05), Vec3(0, -0.5, 0));
  }
  void drive() {
    Body& b = world.bodies[static_cast<size_t>(cube)];
    b.p = b.mass * Vec3(0, 1.0, 0);
    b.l = b.inertia_world() * Vec3(10.0, 0, 0);
  }
};

TEST(Hybrid, AWedgedCubeCostsNoMoreStepsThanAFreeOne) {
  // Wedged: 0.1 mm from both walls, in contact. Its rotation bound (0.9 m/s
  // at its corners) is above v_min, so the search of each wall pair would
  // step by a fraction of 0.1 mm at a time (hundreds of steps a frame); as
  // a sliding contact it is the position update's and costs one step a
  // pair. Free: 1 cm from both walls, a few steps a pair.
  Slot wedged(1e-4);
  Slot free(1e-2);
  FrameLoop a(wedged.world);
  FrameLoop b(free.world);
  for (int f = 0; f < 5; ++f) {
    wedged.drive();
    free.drive();
    a.step();
    b.step();
    const RetroactiveStats& ws = a.retroactive_detection().stats();
    const RetroactiveStats& fs = b.retroactive_detection().stats();
    EXPECT_EQ(ws.pairs, 2) << "frame " << f;
    EXPECT_EQ(fs.pairs, 2) << "frame " << f;
    EXPECT_GT(fs.steps, 0) << "frame " << f;
    EXPECT_LE(ws.steps, fs.steps) << "frame " << f;
    EXPECT_EQ(ws.resting_pairs, 2) << "frame " << f;
    EXPECT_EQ(ws.events + fs.events, 0) << "frame " << f;
    EXPECT_TRUE(collision::find_overlaps(wedged.world, 1e-6).empty()) << "frame " << f;
  }
}

TEST(Hybrid, PureRetroactiveDetectionBouncesByTheRestitutionLawAtEveryBounce) {
  // A ball between a floor and a ceiling 0.3 m apart (less its diameter),
  // without gravity, fast enough to bounce up to three times in a frame:
  // every bounce restitutes ε = 0.8 of the normal velocity, at the time the
  // exact motion has it.
  World w = test::empty_world(Vec3::Zero());
  w.materials[0].restitution = 0.8;
  w.settings.solver.restitution_threshold = 0.0;
  w.settings.solver.hybrid_max_collisions = 1000000;
  test::add_static_box(w, Vec3(1, 1, 0.1), Vec3(0, 0, -0.1));
  test::add_static_box(w, Vec3(1, 1, 0.1), Vec3(0, 0, 0.6));
  const int ball = test::add_body(w, Shape::build({ConvexPart::make_sphere(Vec3::Zero(), 0.1)}).value(),
                                  Vec3(0, 0, 0.25));
  Body& b = w.bodies[static_cast<size_t>(ball)];
  b.p = b.mass * Vec3(0, 0, 30.0);
  const double delta = 0.5 * w.settings.solver.contact_tolerance;
  FrameLoop sim(w);
  // Bounce k at t_k: 0.15 m to the ceiling first, then 0.3 m at 30·0.8^k m/s.
  double t_exact = 0.15 / 30.0;
  double speed = 30.0;
  double early = 0.0;
  int bounces = 0;
  int most_in_a_frame = 0;
  double energy = w.kinetic_energy();
  for (int f = 0; f < 10; ++f) {
    const double frame_start = w.time;
    sim.step();
    const auto& collisions = sim.retroactive_detection().collisions();
    most_in_a_frame = std::max(most_in_a_frame, static_cast<int>(collisions.size()));
    for (const RetroactiveCollision& c : collisions) {
      EXPECT_EQ(c.contacts, 1);
      EXPECT_NEAR(c.normal_velocity_before, -speed, 1e-8 * speed) << "bounce " << bounces;
      EXPECT_NEAR(c.normal_velocity_after, 0.8 * speed, 1e-8 * speed) << "bounce " << bounces;
      // Each contact is found early, within δ of the surface (conservative
      // advancement), so the ball turns back up to δ short of it: bounce k
      // is early by at most Σ_{i≤k} δ / v_i.
      early += delta / speed;
      EXPECT_LE(frame_start + c.time, t_exact + 1e-12) << "bounce " << bounces;
      EXPECT_GE(frame_start + c.time, t_exact - early) << "bounce " << bounces;
      ++bounces;
      speed *= 0.8;
      t_exact += 0.3 / speed;
    }
    EXPECT_TRUE(collision::find_overlaps(w, 1e-6).empty()) << "frame " << f;
    EXPECT_LE(w.kinetic_energy(), energy * (1.0 + 1e-12)) << "frame " << f;
    energy = w.kinetic_energy();
  }
  EXPECT_EQ(most_in_a_frame, 3);  // 10 ms apart at 30 m/s, in 33 ms frames
  // Every bounce of the exact motion within the 10 frames took place.
  EXPECT_GT(t_exact, 10.0 * kDt);
  EXPECT_EQ(bounces, 10);
}

// A pile thrown down fast: retroactive detection resolves first impacts,
// OBA the rest, and nothing overlaps after any frame.
World thrown_pile(int seed) {
  World w = test::random_pile(seed, 16);
  for (Body& b : w.bodies) {
    if (b.is_dynamic()) b.p = b.mass * Vec3(0, 0, -8.0);
  }
  return w;
}

TEST(Hybrid, ThrownPilesNeverOverlap) {
  for (int seed = 0; seed < 2; ++seed) {
    World w = thrown_pile(seed);
    w.settings.solver.hybrid_max_collisions = 2;
    w.settings.solver.hybrid_min_velocity = 0.5;
    FrameLoop sim(w);
    int events = 0;
    for (int f = 1; f <= 15; ++f) {
      const FrameStats stats = sim.step();
      events += stats.rd_events;
      EXPECT_EQ(stats.rd_events, static_cast<int>(sim.retroactive_detection().collisions().size()));
      for (const Body& b : w.bodies) ASSERT_TRUE(b.x.allFinite() && b.q.coeffs().allFinite());
      for (const auto& o : collision::find_overlaps(w, 1e-6)) {
        ADD_FAILURE() << "seed " << seed << " frame " << f << ": " << w.bodies[o.body_a].name << " and "
                      << w.bodies[o.body_b].name << " overlap by " << o.depth;
      }
    }
    EXPECT_GT(events, 0) << "seed " << seed;
  }
}

// Every pose and momentum of two runs, bit for bit.
void expect_same_worlds(const World& a, const World& b) {
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_TRUE(a.bodies[i].x == b.bodies[i].x && a.bodies[i].q.coeffs() == b.bodies[i].q.coeffs() &&
                a.bodies[i].p == b.bodies[i].p && a.bodies[i].l == b.bodies[i].l)
        << a.bodies[i].name;
  }
}

TEST(Hybrid, RetroactiveDetectionThatResolvesNothingIsPureOBABitForBit) {
  // c_max = 0 is pure OBA by construction (RD does not run). v_min = ∞ runs
  // RD, which then resolves no collision: the targets and momenta must be
  // free flight's to the bit.
  World pure = thrown_pile(1);
  World blind = thrown_pile(1);
  blind.settings.solver.hybrid_max_collisions = 1;
  blind.settings.solver.hybrid_min_velocity = 1e300;
  FrameLoop a(pure);
  FrameLoop b(blind);
  int met = 0;
  for (int f = 0; f < 12; ++f) {
    a.step();
    const FrameStats stats = b.step();
    EXPECT_EQ(stats.rd_events, 0);
    met += stats.close_pairs;
  }
  EXPECT_GT(met, 0);
  expect_same_worlds(pure, blind);
}

TEST(Hybrid, IsDeterministic) {
  World first = thrown_pile(2);
  World second = thrown_pile(2);
  for (World* w : {&first, &second}) w->settings.solver.hybrid_max_collisions = 3;
  FrameLoop a(first);
  FrameLoop b(second);
  for (int f = 0; f < 10; ++f) {
    a.step();
    b.step();
  }
  expect_same_worlds(first, second);
}

}  // namespace
}  // namespace oba
