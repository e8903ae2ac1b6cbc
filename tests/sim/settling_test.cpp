// Issue-level behaviour of whole runs: stacks come to rest and stay there,
// a tumbling body's energy only falls, frictionless spheres keep sliding,
// a chain of sticks swings without stretching or gaining energy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "oba/collision/close_pairs.h"
#include "oba/sim/frame_loop.h"
#include "test_world.h"

namespace oba {
namespace {

int add_static(World& w, const Vec3& half, const Vec3& x, const Quat& q = Quat::Identity()) {
  const int i = test::add_box(w, half, x, q);
  w.bodies[i].kind = BodyKind::kStatic;
  w.assign_mass(w.bodies[i]);
  return i;
}

// The position update's guarantee (docs/position-update.md): no pair
// overlaps by more than overlap_tolerance times the smaller diameter.
void expect_no_overlap(const World& w, int frame) {
  for (const auto& o : collision::find_overlaps(w, 1e-9)) {
    const double diameter = std::min(w.shape_of(w.bodies[static_cast<size_t>(o.body_a)]).diameter(),
                                     w.shape_of(w.bodies[static_cast<size_t>(o.body_b)]).diameter());
    if (o.depth <= w.settings.solver.overlap_tolerance * diameter) continue;
    ADD_FAILURE() << "frame " << frame << ": " << w.bodies[o.body_a].name << " and " << w.bodies[o.body_b].name
                  << " overlap by " << o.depth;
  }
}

// `cubes` unit cubes released one above another into a 1.2 m square shaft.
World shaft_stack(int cubes) {
  World w = test::empty_world();
  add_static(w, Vec3(2, 2, 0.5), Vec3(0, 0, -0.5));
  add_static(w, Vec3(0.25, 1.0, 8), Vec3(-0.85, 0, 8));
  add_static(w, Vec3(0.25, 1.0, 8), Vec3(0.85, 0, 8));
  add_static(w, Vec3(0.6, 0.25, 8), Vec3(0, -0.85, 8));
  add_static(w, Vec3(0.6, 0.25, 8), Vec3(0, 0.85, 8));
  for (int i = 0; i < cubes; ++i) {
    const Quat q(Eigen::AngleAxisd(0.05 * ((i % 3) - 1), Vec3(1, 2, 0).normalized()));
    test::add_box(w, Vec3(0.5, 0.5, 0.5), Vec3(0.03 * ((i % 2) ? 1 : -1), 0.02 * ((i % 3) - 1), 0.6 + 1.3 * i), q);
  }
  return w;
}

void expect_stack_settles_and_rests(int cubes, int settle_frames, int rest_frames) {
  World w = shaft_stack(cubes);
  FrameLoop sim(w);
  for (int f = 1; f <= settle_frames; ++f) {
    sim.step();
    expect_no_overlap(w, f);
  }
  // Resting: no body moves more than 1e-6 m in any frame.
  std::vector<Vec3> last;
  for (const Body& b : w.bodies) last.push_back(b.x);
  for (int f = 1; f <= rest_frames; ++f) {
    sim.step();
    for (size_t i = 0; i < w.bodies.size(); ++i) {
      ASSERT_LT((w.bodies[i].x - last[i]).norm(), 1e-6) << w.bodies[i].name << " moved in rest frame " << f;
      last[i] = w.bodies[i].x;
    }
  }
  // Stacked: each cube on the one below.
  for (int i = 0; i < cubes; ++i) EXPECT_NEAR(w.bodies[5 + i].x.z(), 0.5 + i, 0.05);
}

TEST(Settling, ThreeCubeStackComesToRestAndStays) { expect_stack_settles_and_rests(3, 150, 60); }

TEST(Settling, TumblingBodyOnTheFloorOnlyLosesEnergy) {
  World w = test::empty_world();
  add_static(w, Vec3(10, 10, 0.5), Vec3(0, 0, -0.5));
  const int box = test::add_box(w, Vec3(0.3, 0.5, 0.2), Vec3(0, 0, 0.8),
                                Quat(Eigen::AngleAxisd(0.4, Vec3(1, 1, 0).normalized())));
  w.bodies[box].p = w.bodies[box].mass * Vec3(1.5, 0, 0);
  w.bodies[box].l = w.bodies[box].inertia_world() * Vec3(0, 4, 1);
  FrameLoop sim(w);
  double energy = w.kinetic_energy() + w.potential_energy();
  for (int f = 1; f <= 150; ++f) {
    sim.step();
    expect_no_overlap(w, f);
    const double now = w.kinetic_energy() + w.potential_energy();
    // Neither the impulses nor, through the energy guard, the position
    // update's projection out of the floor add energy
    // (docs/contact-response.md); rounding aside.
    EXPECT_LE(now, energy + 1e-9 * std::abs(energy)) << "frame " << f;
    energy = now;
  }
}

TEST(Settling, FrictionlessSphereInABowlKeepsSliding) {
  World w = test::empty_world();
  w.materials[0].friction = 0.0;
  w.materials[0].restitution = 0.0;
  // A V-shaped trough of two static slabs at ±20°.
  const double tilt = 20.0 * 3.14159265358979 / 180.0;
  for (double side : {-1.0, 1.0}) {
    const Quat q(Eigen::AngleAxisd(-side * tilt, Vec3::UnitY()));
    add_static(w, Vec3(3, 3, 0.25), q * Vec3(0, 0, -0.25) + Vec3(side * 2.8, 0, 0), q);
  }
  w.shapes.push_back(Shape::build({ConvexPart::make_sphere(Vec3::Zero(), 0.3)}).value());
  Body s;
  s.name = "sphere";
  s.shape = static_cast<int>(w.shapes.size()) - 1;
  s.material = 0;
  // On the right slab, resting on its surface, 1.5 m from the bottom line.
  const Quat q(Eigen::AngleAxisd(-tilt, Vec3::UnitY()));
  const Vec3 surface = Vec3(2.8, 0, 0) + q * Vec3(-1.5, 0, 0);
  s.x = surface + q * Vec3(0, 0, 0.3 + 1e-4);
  w.assign_mass(s);
  w.bodies.push_back(s);
  const int sphere = static_cast<int>(w.bodies.size()) - 1;
  FrameLoop sim(w);
  const Body& ball = w.bodies[sphere];
  auto energy = [&] { return ball.kinetic_energy() - ball.mass * w.settings.gravity.dot(ball.x); };
  // The gap between the sphere and the slab it is not on: only there, at
  // the trough's kink, does the plastic impact take energy.
  auto far_gap = [&] {
    const double side = ball.x.x() > 0 ? -1.0 : 1.0;
    const Vec3 n = Quat(Eigen::AngleAxisd(-side * tilt, Vec3::UnitY())) * Vec3::UnitZ();
    return n.dot(ball.x - Vec3(side * 2.8, 0, 0)) - 0.3;
  };
  double max_speed = 0.0;
  int crossings = 0;
  double last_x = ball.x.x(), last_energy = energy(), last_gap = far_gap();
  for (int f = 1; f <= 240; ++f) {
    sim.step();
    expect_no_overlap(w, f);
    max_speed = std::max(max_speed, ball.velocity().norm());
    if ((last_x > 0) != (ball.x.x() > 0)) ++crossings;
    const double gap = far_gap();
    // Sliding on one slab, frictionless: no energy lost (nor gained).
    if ((last_x > 0) == (ball.x.x() > 0) && std::min(gap, last_gap) > w.settings.solver.contact_tolerance) {
      EXPECT_NEAR(energy(), last_energy, 1e-9 * std::abs(last_energy)) << "frame " << f;
    }
    EXPECT_LE(energy(), last_energy + 1e-9 * std::abs(last_energy)) << "frame " << f;
    last_x = ball.x.x();
    last_energy = energy();
    last_gap = gap;
  }
  EXPECT_GT(crossings, 5);  // it slides back and forth through the bottom
  EXPECT_GT(max_speed, 1.0);
}

// A jack (three crossed bars) balanced on the ends of two bars, a pose taken
// from a run of the paper's Jacks at a contact tolerance of 1 mm, where it
// see-sawed: the acceleration update saw it stand on one bar end alone,
// tipped it onto the other, and so on every frame (alone on the floor at
// 1 mm it still does: two contacts a frame, never asleep). The response
// stages must see both feet: four contacts every frame, no motion, asleep
// as soon as sleeping allows (docs/contact-response.md).
TEST(Settling, JackOnTwoBarEndsIsBracedByBothAndSleeps) {
  World w = test::empty_world();
  add_static(w, Vec3(4, 4, 0.5), Vec3(0, 0, -0.5));
  std::vector<ConvexPart> bars;
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 half = Vec3::Constant(0.1);
    half[axis] = 0.5;
    bars.push_back(ConvexPart::make_polyhedron(ConvexPolyhedron::box(half)));
  }
  const int jack = test::add_body(w, Shape::build(std::move(bars)).value(), Vec3(0, 0, 0.4253346236460273),
                                  Quat(-0.30436673096317934, 0.7324760699119398, 0.5620148518518239,
                                       -0.2344760251861996).normalized());
  FrameLoop sim(w);
  const Vec3 start = w.bodies[jack].x;
  int asleep_from = -1;
  for (int f = 1; f <= 60; ++f) {
    const FrameStats s = sim.step();
    ASSERT_EQ(s.contacts, 4) << "frame " << f;
    EXPECT_LT((w.bodies[jack].x - start).norm(), 1e-4) << "frame " << f;
    if (s.awake_bodies == 0 && asleep_from < 0) asleep_from = f;
  }
  EXPECT_EQ(asleep_from, w.settings.solver.sleep.frames);
}

}  // namespace
}  // namespace oba
