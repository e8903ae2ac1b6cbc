// Critical vertices (section 3.1.5, footnote 2): the slab and the wrong side.
#include "oba/collision/critical_vertices.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "reference.h"

namespace oba::collision {
namespace {

const ConvexPart kCube = ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 0.5, 0.5)));

CriticalVertices critical_of(const ConvexPart& a, const Pose& pa, const ConvexPart& b, const Pose& pb, double slab,
                             SeparatingPlane* plane_out = nullptr) {
  PairCache cache;
  NarrowPhaseScratch scratch;
  const PlacedPart A(a, pa), B(b, pb);
  const SeparatingPlane plane = separating_plane(A, B, cache, scratch);
  if (plane_out != nullptr) *plane_out = plane;
  CriticalVertices out;
  find_critical_vertices(A, B, plane, slab, out);
  return out;
}

std::vector<int> bottom_or_top(const ConvexPart& p, double sign) {
  std::vector<int> ids;
  for (int i = 0; i < 8; ++i) {
    if (sign * p.polyhedron.vertices()[static_cast<size_t>(i)].z() > 0) ids.push_back(i);
  }
  return ids;
}

TEST(CriticalVertices, StackedCubesShareTheirFacingFaces) {
  const Pose pb{Vec3(0.1, 0, 1.01), Quat::Identity()};  // 1 cm apart
  const CriticalVertices c = critical_of(kCube, Pose{}, kCube, pb, 0.02);
  EXPECT_EQ(c.a, bottom_or_top(kCube, +1));  // A's top face
  EXPECT_EQ(c.b, bottom_or_top(kCube, -1));  // B's bottom face
  // A slab thinner than half the gap holds nothing.
  const CriticalVertices none = critical_of(kCube, Pose{}, kCube, pb, 0.004);
  EXPECT_TRUE(none.a.empty());
  EXPECT_TRUE(none.b.empty());
}

TEST(CriticalVertices, WrongSideCountsHoweverDeep) {
  // B tilted into A: one of its bottom corners is far past the plane, the
  // others are far above it; a thin slab still reports the deep corner.
  const Quat q(Eigen::AngleAxisd(0.6, Vec3(1, 1, 0).normalized()));
  SeparatingPlane plane;
  const CriticalVertices c = critical_of(kCube, Pose{}, kCube, Pose{Vec3(0, 0, 1.0), q}, 1e-6, &plane);
  ASSERT_TRUE(plane.overlapping());
  ASSERT_FALSE(c.b.empty());
  const PlacedPart B(kCube, Pose{Vec3(0, 0, 1.0), q});
  for (int i : c.b) EXPECT_LE(plane.n.dot(B.world_vertex(i)), plane.d + 1e-6);
}

TEST(CriticalVertices, SphereSupportHasItsOwnId) {
  const ConvexPart ball = ConvexPart::make_sphere(Vec3::Zero(), 0.25);
  const CriticalVertices c = critical_of(kCube, Pose{}, ball, Pose{Vec3(0, 0, 0.76), Quat::Identity()}, 0.02);
  EXPECT_EQ(c.b, std::vector<int>{kSphereSupport});
  EXPECT_EQ(c.a.size(), 4u);
  const CriticalVertices far = critical_of(kCube, Pose{}, ball, Pose{Vec3(0, 0, 0.9), Quat::Identity()}, 0.02);
  EXPECT_TRUE(far.b.empty());
}

TEST(CriticalVertices, MatchesDirectEvaluationOnRandomPairs) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> slab(0.0, 0.3);
  for (int i = 0; i < 500; ++i) {
    const ConvexPart a = ConvexPart::make_polyhedron(reference::random_polyhedron(rng, 20, 1.0));
    const ConvexPart b = ConvexPart::make_polyhedron(reference::random_polyhedron(rng, 20, 1.0));
    const Pose pa{Vec3::Zero(), reference::random_rotation(rng)};
    const Pose pb{Vec3(0.3, -0.2, 1.6), reference::random_rotation(rng)};
    const double w = slab(rng);
    SeparatingPlane plane;
    const CriticalVertices c = critical_of(a, pa, b, pb, w, &plane);
    std::vector<int> ea, eb;
    const auto wa = reference::world_vertices(a.polyhedron, pa), wb = reference::world_vertices(b.polyhedron, pb);
    for (int k = 0; k < static_cast<int>(wa.size()); ++k) {
      const double h = plane.n.dot(wa[static_cast<size_t>(k)]) - plane.d;
      if (std::abs(h) <= w || h > 0) ea.push_back(k);
    }
    for (int k = 0; k < static_cast<int>(wb.size()); ++k) {
      const double h = plane.n.dot(wb[static_cast<size_t>(k)]) - plane.d;
      if (std::abs(h) <= w || h < 0) eb.push_back(k);
    }
    EXPECT_EQ(c.a, ea);
    EXPECT_EQ(c.b, eb);
    // The support vertices are always critical when the pair is close.
    if (plane.distance < 2 * w) {
      EXPECT_FALSE(c.a.empty());
      EXPECT_FALSE(c.b.empty());
    }
  }
}

}  // namespace
}  // namespace oba::collision
