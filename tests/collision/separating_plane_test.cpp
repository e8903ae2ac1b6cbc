// The separating plane of random pairs of polyhedra, boxes and spheres in
// random poses, against the brute-force references of reference.h.
#include "oba/collision/separating_plane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "reference.h"

namespace oba::collision {
namespace {

using reference::random_box;
using reference::random_polyhedron;
using reference::random_rotation;

struct Case {
  ConvexPart a, b;
  Pose pa, pb;
};

ConvexPart random_part(std::mt19937_64& rng, int kind) {
  std::uniform_int_distribution<int> points(5, 50);
  std::uniform_real_distribution<double> r(0.3, 1.5);
  switch (kind) {
    case 0: return ConvexPart::make_polyhedron(random_box(rng, 1.0));
    case 1: return ConvexPart::make_polyhedron(random_polyhedron(rng, points(rng), r(rng)));
    default: return ConvexPart::make_sphere(Vec3(0.1, -0.2, 0.05), r(rng));
  }
}

double part_radius(const ConvexPart& p) {
  if (p.is_sphere()) return p.radius + p.center.norm();
  double r = 0;
  for (const Vec3& v : p.polyhedron.vertices()) r = std::max(r, v.norm());
  return r;
}

// Random pairs at centre distances from deep overlap to well apart.
Case random_case(std::mt19937_64& rng, int kind_a, int kind_b) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.1, 1.3);
  Case c{random_part(rng, kind_a), random_part(rng, kind_b), {}, {}};
  c.pa = Pose{Vec3(g(rng), g(rng), g(rng)), random_rotation(rng)};
  const Vec3 dir = Vec3(g(rng), g(rng), g(rng)).normalized();
  const double reach = part_radius(c.a) + part_radius(c.b);
  c.pb = Pose{c.pa.position + u(rng) * reach * dir, random_rotation(rng)};
  return c;
}

// The reference signed distance: the distance when apart, minus the depth.
struct Reference {
  double distance;
  Vec3 n;  // for overlaps: a minimum translation direction (zero if unknown)
};

Reference reference_of(const Case& c) {
  const bool sa = c.a.is_sphere(), sb = c.b.is_sphere();
  if (sa && sb) {
    const Vec3 d = c.pb.apply(c.b.center) - c.pa.apply(c.a.center);
    return {d.norm() - c.a.radius - c.b.radius, d.normalized()};
  }
  if (sa || sb) {
    const ConvexPart& poly = sa ? c.b : c.a;
    const ConvexPart& ball = sa ? c.a : c.b;
    const Vec3 centre = (sa ? c.pa : c.pb).apply(ball.center);
    const double s = reference::point_polyhedron_signed_distance(centre, poly.polyhedron, sa ? c.pb : c.pa);
    return {s - ball.radius, Vec3::Zero()};
  }
  // The origin inside M = B − A decides overlap; apart, the feature pairs
  // give the distance.
  const reference::Penetration p = reference::minkowski_penetration(c.a.polyhedron, c.pa, c.b.polyhedron, c.pb);
  if (p.depth > 0) return {-p.depth, p.n};
  return {reference::polyhedra_distance(c.a.polyhedron, c.pa, c.b.polyhedron, c.pb), Vec3::Zero()};
}

std::vector<Vec3> points_of(const ConvexPart& p, const Pose& pose, const Vec3& n, bool is_a) {
  if (p.is_sphere()) return {pose.apply(p.center) + (is_a ? 1.0 : -1.0) * p.radius * n};
  return reference::world_vertices(p.polyhedron, pose);
}

struct Tally {
  int separated = 0, overlapping = 0;
  double worst_distance_error = 0.0;  // relative to max(|distance|, 1e-3 · size)
};

void check_case(const Case& c, Tally& tally) {
  PairCache cache;
  NarrowPhaseScratch scratch;
  const PlacedPart a(c.a, c.pa), b(c.b, c.pb);
  const SeparatingPlane plane = separating_plane(a, b, cache, scratch);
  const Reference ref = reference_of(c);
  const double size = part_radius(c.a) + part_radius(c.b);
  ASSERT_NEAR(plane.n.norm(), 1.0, 1e-14);
  EXPECT_NEAR(plane.d, 0.5 * (plane.max_a + plane.min_b), 1e-15 * size);

  // The plane separates (separated pairs) and measures its own gap.
  const std::vector<Vec3> va = points_of(c.a, c.pa, plane.n, true);
  const std::vector<Vec3> vb = points_of(c.b, c.pb, plane.n, false);
  const double gap = reference::separation_along(va, vb, plane.n);
  EXPECT_NEAR(gap, plane.distance, 1e-12 * size);
  if (ref.distance > 1e-9 * size) {
    ++tally.separated;
    for (const Vec3& q : va) EXPECT_LE(plane.n.dot(q), plane.d + 1e-9 * size);
    for (const Vec3& q : vb) EXPECT_GE(plane.n.dot(q), plane.d - 1e-9 * size);
  } else {
    ++tally.overlapping;
  }
  // Distance (or minus depth) against the reference.
  const double scale = std::max(std::abs(ref.distance), 1e-3 * size);
  const double error = std::abs(plane.distance - ref.distance) / scale;
  tally.worst_distance_error = std::max(tally.worst_distance_error, error);
  EXPECT_LE(error, 1e-9) << "distance " << plane.distance << " reference " << ref.distance;

  // Warm = cold: the same pose again, then a small motion of B.
  const SeparatingPlane again = separating_plane(a, b, cache, scratch);
  EXPECT_EQ(again.distance, plane.distance);
  EXPECT_EQ(again.n, plane.n);
  Pose moved = c.pb;
  moved.position += Vec3(1e-3, -2e-3, 1.5e-3) * size;
  moved.orientation = (Quat(Eigen::AngleAxisd(2e-3, Vec3(0.3, 0.5, 0.8).normalized())) * moved.orientation).normalized();
  const PlacedPart bm(c.b, moved);
  PairCache cold_cache;
  const SeparatingPlane warm = separating_plane(a, bm, cache, scratch);
  const SeparatingPlane cold = separating_plane(a, bm, cold_cache, scratch);
  EXPECT_NEAR(warm.distance, cold.distance, 1e-12 * size);
  if (std::abs(cold.distance) > 1e-6 * size) {
    EXPECT_NEAR((warm.n - cold.n).norm(), 0.0, 1e-9);
  }
}

class RandomPairs : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(RandomPairs, PlaneSeparatesAndDistanceMatchesBruteForce) {
  const auto [ka, kb] = GetParam();
  std::mt19937_64 rng(1000 + 10 * ka + kb);
  Tally tally;
  const int count = (ka == 1 && kb == 1) ? 400 : 700;
  for (int i = 0; i < count; ++i) {
    const Case c = random_case(rng, ka, kb);
    check_case(c, tally);
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "case " << i;
      return;
    }
  }
  // Both regimes are exercised.
  EXPECT_GT(tally.separated, count / 5);
  EXPECT_GT(tally.overlapping, count / 10);
  std::ostringstream worst;
  worst << std::scientific << tally.worst_distance_error;
  RecordProperty("worst_relative_distance_error", worst.str());
}

// 0 box, 1 random polyhedron (5–50 points), 2 sphere.
INSTANTIATE_TEST_SUITE_P(Kinds, RandomPairs,
                         ::testing::Values(std::pair{0, 0}, std::pair{0, 1}, std::pair{1, 1}, std::pair{1, 0},
                                           std::pair{0, 2}, std::pair{2, 1}, std::pair{2, 2}));

// For boxes the minimum translation is the best of the 15 separating axes
// (3 + 3 face normals, 9 edge cross products), each in both senses.
TEST(SeparatingPlane, BoxOverlapIsTheBestOfFifteenAxes) {
  std::mt19937_64 rng(77);
  int overlapping = 0;
  for (int i = 0; i < 1500; ++i) {
    const Case c = random_case(rng, 0, 0);
    const std::vector<Vec3> va = reference::world_vertices(c.a.polyhedron, c.pa);
    const std::vector<Vec3> vb = reference::world_vertices(c.b.polyhedron, c.pb);
    std::vector<Vec3> axes;
    const Mat3 ra = c.pa.rotation(), rb = c.pb.rotation();
    for (int k = 0; k < 3; ++k) {
      axes.push_back(ra.col(k));
      axes.push_back(rb.col(k));
      for (int m = 0; m < 3; ++m) {
        const Vec3 x = ra.col(k).cross(rb.col(m));
        if (x.norm() > 1e-9) axes.push_back(x.normalized());
      }
    }
    double best = -1e300;
    for (const Vec3& u : axes) best = std::max({best, reference::separation_along(va, vb, u), reference::separation_along(va, vb, -u)});
    if (best >= 0) continue;  // separated: not this test's business
    ++overlapping;
    PairCache cache;
    NarrowPhaseScratch scratch;
    const SeparatingPlane plane = separating_plane(PlacedPart(c.a, c.pa), PlacedPart(c.b, c.pb), cache, scratch);
    EXPECT_NEAR(plane.distance, best, 1e-12 * 4.0) << "case " << i;
    EXPECT_NEAR(reference::separation_along(va, vb, plane.n), best, 1e-12 * 4.0);
  }
  EXPECT_GT(overlapping, 300);
}

TEST(SeparatingPlane, OverlapDirectionAttainsTheMinkowskiDepth) {
  // Along the returned n, B must escape by exactly the reference depth.
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Case c = random_case(rng, 1, 1);
    const reference::Penetration p = reference::minkowski_penetration(c.a.polyhedron, c.pa, c.b.polyhedron, c.pb);
    if (!(p.depth > 1e-6)) continue;
    ++checked;
    PairCache cache;
    NarrowPhaseScratch scratch;
    const SeparatingPlane plane = separating_plane(PlacedPart(c.a, c.pa), PlacedPart(c.b, c.pb), cache, scratch);
    const std::vector<Vec3> va = reference::world_vertices(c.a.polyhedron, c.pa);
    const std::vector<Vec3> vb = reference::world_vertices(c.b.polyhedron, c.pb);
    EXPECT_NEAR(-reference::separation_along(va, vb, plane.n), p.depth, 1e-9 * std::max(p.depth, 1e-3));
    // Translating B by depth·n leaves the pair just touching.
    Pose escaped = c.pb;
    escaped.position += p.depth * plane.n;
    EXPECT_NEAR(reference::polyhedra_distance(c.a.polyhedron, c.pa, c.b.polyhedron, escaped), 0.0, 1e-9);
  }
  EXPECT_GT(checked, 50);
}

TEST(SeparatingPlane, AcrossTheTouchingLimit) {
  // Pairs brought to touch, then moved by δ from −1e-7 to 1e-7 of their size
  // along the starting n. Apart, the distance is δ exactly (the gap along n
  // is δ, a lower bound, and the touching points are δ apart, an upper
  // bound); into overlap, the depth is the Minkowski reference's. Cold and
  // warm, with the warm cache carried across the change of regime.
  std::mt19937_64 rng(44);
  NarrowPhaseScratch scratch;
  for (int i = 0; i < 360; ++i) {
    const Case c = random_case(rng, i % 3, (i / 3) % 3);
    const double size = part_radius(c.a) + part_radius(c.b);
    PairCache first;
    const PlacedPart a(c.a, c.pa);
    const SeparatingPlane start = separating_plane(a, PlacedPart(c.b, c.pb), first, scratch);
    Pose touching = c.pb;
    touching.position -= start.distance * start.n;
    PairCache warm;
    for (double delta : {1e-7, 1e-9, 1e-11, 0.0, -1e-11, -1e-9, -1e-7}) {
      Pose pb = touching;
      pb.position += delta * size * start.n;
      PairCache cold;
      const SeparatingPlane pc = separating_plane(a, PlacedPart(c.b, pb), cold, scratch);
      const SeparatingPlane pw = separating_plane(a, PlacedPart(c.b, pb), warm, scratch);
      const double expected = delta >= 0 ? delta * size : reference_of(Case{c.a, c.b, c.pa, pb}).distance;
      EXPECT_NEAR(pc.distance, expected, 1e-12 * size) << "case " << i << " delta " << delta;
      EXPECT_NEAR(pw.distance, pc.distance, 1e-13 * size);
    }
  }
}

TEST(SeparatingPlane, ExtremeProportionsAndScales) {
  // Thin plates, long rods and a 1 cm cube against a 100 m floor, near
  // contact and at small tilts: the distance to 1e-9 of itself (floored at
  // 1e-9 of the pair's size, far below the 1e-3 of the general test).
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> gap(1e-6, 1e-2), tilt(-1e-3, 1e-3), slide(-1, 1);
  const std::vector<Vec3> shapes = {Vec3(50, 50, 0.5), Vec3(2, 2, 1e-3), Vec3(3, 0.01, 0.01), Vec3(0.005, 0.005, 0.005)};
  NarrowPhaseScratch scratch;
  int checked = 0;
  for (int i = 0; i < 400; ++i) {
    const ConvexPart a = ConvexPart::make_polyhedron(ConvexPolyhedron::box(shapes[static_cast<size_t>(i % 4)]));
    const ConvexPart b = ConvexPart::make_polyhedron(ConvexPolyhedron::box(shapes[static_cast<size_t>((i / 4) % 4)]));
    const Quat qa(Eigen::AngleAxisd(tilt(rng), Vec3::UnitX()) * Eigen::AngleAxisd(tilt(rng), Vec3::UnitY()));
    const Quat qb = (i % 3 == 0) ? reference::random_rotation(rng)
                                 : Quat(Eigen::AngleAxisd(tilt(rng), Vec3::UnitY()) * Eigen::AngleAxisd(slide(rng), Vec3::UnitZ()));
    const Pose pa{Vec3::Zero(), qa};
    Pose pb{Vec3(slide(rng), slide(rng), 0), qb};
    // Put B just above A along z: a first query, then shift by the gap wanted.
    pb.position.z() = 200;
    PairCache probe;
    const SeparatingPlane far = separating_plane(PlacedPart(a, pa), PlacedPart(b, pb), probe, scratch);
    pb.position.z() -= far.distance - gap(rng);
    const double size = part_radius(a) + part_radius(b);
    const double ref = reference::polyhedra_distance(a.polyhedron, pa, b.polyhedron, pb);
    if (!(ref > 0)) continue;
    ++checked;
    PairCache cache;
    const SeparatingPlane plane = separating_plane(PlacedPart(a, pa), PlacedPart(b, pb), cache, scratch);
    EXPECT_NEAR(plane.distance, ref, 1e-9 * std::max(ref, 1e-9 * size)) << "case " << i;
    for (const Vec3& q : reference::world_vertices(a.polyhedron, pa)) EXPECT_LE(plane.n.dot(q), plane.d + 1e-12 * size);
    for (const Vec3& q : reference::world_vertices(b.polyhedron, pb)) EXPECT_GE(plane.n.dot(q), plane.d - 1e-12 * size);
  }
  EXPECT_GT(checked, 300);
}

TEST(SeparatingPlane, TouchingBoxesHaveZeroDistanceAndTheFaceNormal) {
  const ConvexPart a = ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(1, 1, 1)));
  const ConvexPart b = ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 0.5, 0.5)));
  const Pose pa{};
  const Pose pb{Vec3(0.2, 0.1, 1.5), Quat(Eigen::AngleAxisd(0.4, Vec3::UnitZ()))};
  PairCache cache;
  NarrowPhaseScratch scratch;
  const SeparatingPlane plane = separating_plane(PlacedPart(a, pa), PlacedPart(b, pb), cache, scratch);
  EXPECT_NEAR(plane.distance, 0.0, 1e-15);
  EXPECT_NEAR((plane.n - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(plane.d, 1.0, 1e-15);
}

TEST(SeparatingPlane, SeparatedVertexToVertexAlongTheSegment) {
  // Two cubes corner to corner along the diagonal: n is the diagonal.
  const ConvexPart box = ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(1, 1, 1)));
  const Vec3 diag = Vec3(1, 1, 1).normalized();
  const Pose pb{Vec3(2, 2, 2) + 0.25 * diag, Quat::Identity()};
  PairCache cache;
  NarrowPhaseScratch scratch;
  const SeparatingPlane plane = separating_plane(PlacedPart(box, Pose{}), PlacedPart(box, pb), cache, scratch);
  EXPECT_NEAR(plane.distance, 0.25, 1e-14);
  EXPECT_NEAR((plane.n - diag).norm(), 0.0, 1e-14);
  EXPECT_NEAR(plane.d, diag.dot(Vec3(1, 1, 1)) + 0.125, 1e-14);
}

TEST(SeparatingPlane, SphereCentreInsideABoxLeavesThroughTheNearestFace) {
  const ConvexPart box = ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(1, 2, 3)));
  const ConvexPart ball = ConvexPart::make_sphere(Vec3::Zero(), 0.5);
  PairCache cache;
  NarrowPhaseScratch scratch;
  const SeparatingPlane plane =
      separating_plane(PlacedPart(box, Pose{}), PlacedPart(ball, Pose{Vec3(0.8, 0.5, 0.0), Quat::Identity()}), cache,
                       scratch);
  EXPECT_NEAR((plane.n - Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(plane.distance, -(0.2 + 0.5), 1e-15);
  // With the sphere as A the normal reverses.
  PairCache other;
  const SeparatingPlane reversed =
      separating_plane(PlacedPart(ball, Pose{Vec3(0.8, 0.5, 0.0), Quat::Identity()}), PlacedPart(box, Pose{}), other,
                       scratch);
  EXPECT_NEAR((reversed.n + Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(reversed.distance, -0.7, 1e-15);
}

TEST(SeparatingPlane, WarmQueryAfterSmallMotionIsCheaper) {
  std::mt19937_64 rng(9);
  int cold_iterations = 0, warm_iterations = 0;
  for (int i = 0; i < 200; ++i) {
    const ConvexPart a = ConvexPart::make_polyhedron(random_polyhedron(rng, 50, 1.0));
    const ConvexPart b = ConvexPart::make_polyhedron(random_polyhedron(rng, 50, 1.0));
    const Pose pa{Vec3::Zero(), random_rotation(rng)};
    Pose pb{Vec3(2.3, 0.1, -0.2), random_rotation(rng)};
    GjkCache cache;
    gjk_distance(PlacedPart(a, pa), PlacedPart(b, pb), cache);
    pb.position += Vec3(1e-3, 0, 0);
    GjkCache cold;
    cold_iterations += gjk_distance(PlacedPart(a, pa), PlacedPart(b, pb), cold).iterations;
    warm_iterations += gjk_distance(PlacedPart(a, pa), PlacedPart(b, pb), cache).iterations;
  }
  EXPECT_LT(2 * warm_iterations, cold_iterations);
}

// A ball over the middle of a 5 m floor, in poses from a random pile (seed
// 32 of the long test) where GJK's direction is tilted by 1e-9: the closest
// feature band then held one corner of the floor, and the plane came out
// along the line to that corner with a gap of -3.5 m, so the position update
// threw the ball through a wall. The plane must be the floor's top.
TEST(SeparatingPlane, BallOverALargeFaceGetsThatFace) {
  const ConvexPart floor = ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(2.5, 2.5, 0.25)));
  const ConvexPart ball = ConvexPart::make_sphere(Vec3::Zero(), 0x1.ac95f56cd2568p-3);
  const Pose floor_pose{Vec3(0, 0, -0.25), Quat::Identity()};
  const Pose ball_pose{Vec3(-0x1.999999a4362dap-2, 0x1.9999998efb921p-2, 0x1.e3fc69edf07e2p-2),
                       Quat(0x1.3d64d6fe3408cp-2, -0x1.0ad42d2d43bbdp-1, -0x1.e4198f88fca7ep-4, -0x1.929dc71c81009p-1)};
  PairCache cache;
  NarrowPhaseScratch scratch;
  const SeparatingPlane plane =
      separating_plane(PlacedPart(floor, floor_pose), PlacedPart(ball, ball_pose), cache, scratch);
  // Within GJK's own tilt of 1e-9 (which moves the far corners by 6e-9).
  EXPECT_LT((plane.n - Vec3::UnitZ()).norm(), 1e-8);
  EXPECT_NEAR(plane.distance, ball_pose.position.z() - ball.radius, 1e-8);
}

}  // namespace
}  // namespace oba::collision
