// Close pairs with caches across calls, find_overlaps, the JSON report.
#include "oba/collision/close_pairs.h"

#include <gtest/gtest.h>

#include <random>

#include "oba/collision/contacts_report.h"
#include "reference.h"
#include "test_world.h"

namespace oba::collision {
namespace {

using testing::add_body;
using testing::box_part;

World stacked_cubes() {
  World world;
  add_body(world, {box_part(Vec3(2, 2, 0.5))}, Pose{Vec3(0, 0, -0.5), Quat::Identity()}, BodyKind::kStatic);
  add_body(world, {box_part(Vec3(0.5, 0.5, 0.5))}, Pose{Vec3(0, 0, 0.5), Quat::Identity()});
  add_body(world, {box_part(Vec3(0.5, 0.5, 0.5))},
           Pose{Vec3(0, 0, 1.5), Quat(Eigen::AngleAxisd(0.5, Vec3::UnitZ()))});
  add_body(world, {ConvexPart::make_sphere(Vec3::Zero(), 0.3)}, Pose{Vec3(1.5, 1.5, 0.31), Quat::Identity()});
  add_body(world, {box_part(Vec3(0.2, 0.2, 0.2))}, Pose{Vec3(-1.5, 1.5, 1.0), Quat::Identity()});  // in the air
  return world;
}

TEST(ClosePairs, FindsTouchingAndNearPairsOnly) {
  const World world = stacked_cubes();
  CollisionDetector detector;
  const auto& close = detector.find_close_pairs(world);
  // floor–cube, floor–sphere (1 cm gap < 2 cm), cube–cube; not the box in the air.
  ASSERT_EQ(close.size(), 3u);
  EXPECT_EQ(close[0].parts, (PartPair{0, 0, 1, 0}));
  EXPECT_EQ(close[1].parts, (PartPair{0, 0, 3, 0}));
  EXPECT_EQ(close[2].parts, (PartPair{1, 0, 2, 0}));
  EXPECT_NEAR(close[1].plane.distance, 0.01, 1e-12);
  for (const ClosePair& c : close) EXPECT_NEAR((c.plane.n - Vec3::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(ClosePairs, WarmCallsAgreeWithColdOnesAcrossFrames) {
  // A random heap moving a little each "iteration": the long-lived detector
  // (warm caches) and a fresh one (cold) agree bit for bit.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  World world;
  for (int i = 0; i < 60; ++i) {
    const Pose pose{Vec3(u(rng), u(rng), u(rng)), reference::random_rotation(rng)};
    if (i % 3 == 0) {
      add_body(world, {ConvexPart::make_polyhedron(reference::random_polyhedron(rng, 16, 0.4))}, pose);
    } else if (i % 3 == 1) {
      add_body(world, {box_part(Vec3(0.3, 0.2, 0.25))}, pose);
    } else {
      add_body(world, {ConvexPart::make_sphere(Vec3::Zero(), 0.3)}, pose);
    }
  }
  std::vector<Pose> poses;
  for (const Body& b : world.bodies) poses.push_back(b.pose());
  CollisionDetector warm;
  std::normal_distribution<double> step(0, 0.003);
  for (int it = 0; it < 20; ++it) {
    CollisionDetector cold;
    const auto w = warm.find_close_pairs(world, poses, 0.05);
    const auto& c = cold.find_close_pairs(world, poses, 0.05);
    ASSERT_EQ(w.size(), c.size());
    for (size_t k = 0; k < w.size(); ++k) {
      EXPECT_EQ(w[k].parts, c[k].parts);
      EXPECT_EQ(w[k].plane.distance, c[k].plane.distance);
      EXPECT_EQ(w[k].plane.n, c[k].plane.n);
      EXPECT_EQ(w[k].plane.d, c[k].plane.d);
    }
    for (Pose& p : poses) p.position += Vec3(step(rng), step(rng), step(rng));
  }
}

TEST(FindOverlaps, ReportsOverlapsBeyondTheTolerance) {
  World world = stacked_cubes();
  EXPECT_TRUE(find_overlaps(world, 1e-9).empty());  // touching is not overlapping
  world.bodies[2].x.z() = 1.4;                      // 10 cm into the lower cube
  world.bodies[3].x.z() = 0.2999;                   // 0.1 mm into the floor
  const auto overlaps = find_overlaps(world, 1e-3);
  ASSERT_EQ(overlaps.size(), 1u);
  EXPECT_EQ(overlaps[0].body_a, 1);
  EXPECT_EQ(overlaps[0].body_b, 2);
  EXPECT_NEAR(overlaps[0].depth, 0.1, 1e-12);
  EXPECT_EQ(find_overlaps(world, 1e-5).size(), 2u);
  // Jointed bodies and static pairs never count.
  world.joints.push_back(Joint{1, 2});
  EXPECT_EQ(find_overlaps(world, 1e-3).size(), 0u);
  add_body(world, {box_part(Vec3(0.4, 0.4, 0.4))}, Pose{Vec3(1.5, -1.5, -0.5), Quat::Identity()},
           BodyKind::kStatic);  // inside the floor
  EXPECT_EQ(find_overlaps(world, 1e-3).size(), 0u);
}

TEST(ContactsReport, ListsPlanesCriticalVerticesAndContacts) {
  World world = stacked_cubes();
  world.frame = 7;
  const nlohmann::json report = contacts_report(world);
  EXPECT_EQ(report["frame"], 7);
  ASSERT_EQ(report["close_pairs"].size(), 3u);
  const nlohmann::json& cubes = report["close_pairs"][2];
  EXPECT_EQ(cubes["body_a"], 1);
  EXPECT_EQ(cubes["name_b"], "body2");
  EXPECT_EQ(cubes["contacts"].size(), 8u);  // the turned cube on the cube
  EXPECT_EQ(cubes["critical_vertices"]["a"].size(), 4u);
  EXPECT_NEAR(cubes["plane"]["d"].get<double>(), 1.0, 1e-12);
  const nlohmann::json& sphere = report["close_pairs"][1];
  EXPECT_EQ(sphere["contacts"].size(), 0u);  // 1 cm apart: close, not touching
  EXPECT_EQ(sphere["critical_vertices"]["b"][0], -1);
  EXPECT_EQ(report["close_pairs"][0]["contacts"].size(), 4u);
}

}  // namespace
}  // namespace oba::collision
