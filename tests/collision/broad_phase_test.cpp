// The broad phase finds exactly the brute-force set of pairs.
#include "oba/collision/broad_phase.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "reference.h"
#include "test_world.h"

namespace oba::collision {
namespace {

// Every pair of parts of different bodies whose boxes (grown by margin/2)
// overlap, without the excluded kinds: O(n²), independently.
std::vector<PartPair> brute_force(const World& world, const std::vector<Pose>& poses, double margin) {
  struct Box {
    int body, part;
    Vec3 lo, hi;
  };
  std::vector<Box> boxes;
  for (int b = 0; b < static_cast<int>(world.bodies.size()); ++b) {
    const auto& parts = world.shape_of(world.bodies[static_cast<size_t>(b)]).parts();
    for (int k = 0; k < static_cast<int>(parts.size()); ++k) {
      const ConvexPart& part = parts[static_cast<size_t>(k)];
      Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
      if (part.is_sphere()) {
        const Vec3 c = poses[static_cast<size_t>(b)].apply(part.center);
        lo = c.array() - part.radius;
        hi = c.array() + part.radius;
      } else {
        for (const Vec3& v : part.polyhedron.vertices()) {
          const Vec3 q = poses[static_cast<size_t>(b)].apply(v);
          lo = lo.cwiseMin(q);
          hi = hi.cwiseMax(q);
        }
      }
      boxes.push_back({b, k, lo.array() - margin / 2, hi.array() + margin / 2});
    }
  }
  std::set<std::pair<int, int>> linked;
  for (const Joint& j : world.joints) linked.insert(std::minmax(j.body_a, j.body_b));
  std::vector<PartPair> out;
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      const Box &p = boxes[i], &q = boxes[j];
      if (p.body == q.body) continue;
      if (!world.bodies[static_cast<size_t>(p.body)].is_dynamic() && !world.bodies[static_cast<size_t>(q.body)].is_dynamic()) continue;
      if (linked.count(std::minmax(p.body, q.body))) continue;
      if ((p.lo.array() > q.hi.array()).any() || (q.lo.array() > p.hi.array()).any()) continue;
      out.push_back(p.body < q.body ? PartPair{p.body, p.part, q.body, q.part} : PartPair{q.body, q.part, p.body, p.part});
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(BroadPhase, EqualsBruteForceOverManyFramesOfMotion) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-3, 3), h(0.05, 0.4);
  std::uniform_int_distribution<int> kind(0, 9);
  World world;
  for (int i = 0; i < 300; ++i) {
    const Pose pose{Vec3(u(rng), u(rng), 0.3 * u(rng)), reference::random_rotation(rng)};
    const int k = kind(rng);
    if (k < 5) {
      testing::add_body(world, {testing::box_part(Vec3(h(rng), h(rng), h(rng)))}, pose);
    } else if (k < 7) {
      testing::add_body(world, {ConvexPart::make_sphere(Vec3::Zero(), h(rng))}, pose);
    } else if (k < 8) {
      // A two-part compound (an L).
      testing::add_body(world, {testing::box_part(Vec3(0.3, 0.05, 0.05)),
                                ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.05, 0.3, 0.05)).transformed(Pose{Vec3(0.25, 0.25, 0), Quat::Identity()}))},
                        pose);
    } else {
      testing::add_body(world, {testing::box_part(Vec3(h(rng), h(rng), h(rng)))}, pose,
                        k == 8 ? BodyKind::kStatic : BodyKind::kAnimated);
    }
  }
  for (int i = 0; i < 40; ++i) world.joints.push_back(Joint{3 * i, 3 * i + 1});
  std::vector<Pose> poses;
  for (const Body& b : world.bodies) poses.push_back(b.pose());
  BroadPhase broad;
  std::normal_distribution<double> step(0, 0.02);
  size_t total = 0;
  for (int frame = 0; frame < 30; ++frame) {
    const double margin = frame % 3 == 0 ? 0.0 : 0.05;
    const std::vector<PartPair> got = broad.find_pairs(world, poses, margin);
    const std::vector<PartPair> want = brute_force(world, poses, margin);
    ASSERT_EQ(got, want) << "frame " << frame;
    total += got.size();
    // Small motions, and after frame 20 a stretch along y that degrades the
    // refitted tree until it is rebuilt.
    for (Pose& p : poses) {
      p.position += Vec3(step(rng), step(rng), step(rng));
      if (frame >= 20) p.position.y() *= 1.3;
      p.orientation = (Quat(Eigen::AngleAxisd(step(rng), Vec3::UnitZ())) * p.orientation).normalized();
    }
  }
  EXPECT_GT(total, 1000u);  // the test is not vacuous
  // Most calls refitted the tree (and were still exact); the stretch forced
  // at least one rebuild beyond the first.
  EXPECT_LT(broad.rebuilds(), 15);
  EXPECT_GE(broad.rebuilds(), 2);
}

TEST(BroadPhase, SkipsPartsOfOneBodyStaticPairsAndJoints) {
  World world;
  const Pose origin{};
  testing::add_body(world, {testing::box_part(Vec3(1, 1, 0.1))}, origin, BodyKind::kStatic);
  testing::add_body(world, {testing::box_part(Vec3(1, 1, 0.1))}, origin, BodyKind::kAnimated);
  testing::add_body(world, {testing::box_part(Vec3(0.2, 0.2, 0.2)),
                            ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.2, 0.2, 0.2)).transformed(Pose{Vec3(0.3, 0, 0), Quat::Identity()}))},
                    origin);
  testing::add_body(world, {testing::box_part(Vec3(0.2, 0.2, 0.2))}, origin);
  world.joints.push_back(Joint{2, 3});
  std::vector<Pose> poses;
  for (const Body& b : world.bodies) poses.push_back(b.pose());
  BroadPhase broad;
  const std::vector<PartPair> pairs = broad.find_pairs(world, poses, 0.0);
  const std::vector<PartPair> want = {{0, 0, 2, 0}, {0, 0, 2, 1}, {0, 0, 3, 0},
                                      {1, 0, 2, 0}, {1, 0, 2, 1}, {1, 0, 3, 0}};
  EXPECT_EQ(pairs, want);
}

}  // namespace
}  // namespace oba::collision
