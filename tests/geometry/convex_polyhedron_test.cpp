#include "oba/geometry/convex_polyhedron.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace oba {
namespace {

// Every vertex lies on or inside every face plane; each face is planar and
// counter-clockwise about its outward normal; V - E + F = 2 (a closed sphere).
void expect_valid(const ConvexPolyhedron& p) {
  const double scale = 1e-12;
  for (const PolyhedronFace& f : p.faces()) {
    ASSERT_GE(f.vertices.size(), 3u);
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-14);
    for (const Vec3& v : p.vertices()) EXPECT_LE(f.normal.dot(v) - f.offset, scale);
    for (int v : f.vertices) EXPECT_NEAR(f.normal.dot(p.vertices()[v]), f.offset, 1e-12);
    const Vec3& a = p.vertices()[f.vertices[0]];
    for (size_t i = 1; i + 1 < f.vertices.size(); ++i) {
      const Vec3 n = (p.vertices()[f.vertices[i]] - a).cross(p.vertices()[f.vertices[i + 1]] - a);
      EXPECT_GT(n.dot(f.normal), 0.0);
    }
  }
  EXPECT_EQ(static_cast<int>(p.vertices().size()) - static_cast<int>(p.edges().size()) +
                static_cast<int>(p.faces().size()),
            2);
}

TEST(ConvexPolyhedron, BoxHasEightVerticesSixQuadsTwelveEdges) {
  const ConvexPolyhedron box = ConvexPolyhedron::box(Vec3(1, 2, 3));
  EXPECT_EQ(box.vertices().size(), 8u);
  EXPECT_EQ(box.faces().size(), 6u);
  EXPECT_EQ(box.edges().size(), 12u);
  for (const PolyhedronFace& f : box.faces()) EXPECT_EQ(f.vertices.size(), 4u);
  expect_valid(box);
}

TEST(ConvexPolyhedron, PrismHasTwoPolygonalCaps) {
  const ConvexPolyhedron prism = ConvexPolyhedron::prism(6, 1.0, 0.5);
  EXPECT_EQ(prism.vertices().size(), 12u);
  EXPECT_EQ(prism.faces().size(), 8u);
  std::multiset<size_t> sizes;
  for (const PolyhedronFace& f : prism.faces()) sizes.insert(f.vertices.size());
  EXPECT_EQ(sizes.count(6), 2u);
  EXPECT_EQ(sizes.count(4), 6u);
  expect_valid(prism);
}

TEST(ConvexPolyhedron, HullOfRandomCloudDropsInteriorPoints) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  std::vector<Vec3> points;
  for (int i = 0; i < 200; ++i) points.emplace_back(g(rng), g(rng), g(rng));
  points.emplace_back(0, 0, 0);  // certainly interior
  const auto hull = ConvexPolyhedron::from_points(points);
  ASSERT_TRUE(hull.ok()) << hull.error();
  expect_valid(hull.value());
  EXPECT_LT(hull.value().vertices().size(), points.size());
  for (const Vec3& p : points) {
    for (const PolyhedronFace& f : hull.value().faces()) EXPECT_LE(f.normal.dot(p) - f.offset, 1e-9);
  }
}

TEST(ConvexPolyhedron, RejectsTooFewPoints) {
  std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const auto hull = ConvexPolyhedron::from_points(points);
  ASSERT_FALSE(hull.ok());
  EXPECT_NE(hull.error().find("at least 4"), std::string::npos);
}

TEST(ConvexPolyhedron, RejectsCoplanarPoints) {
  std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}};
  const auto hull = ConvexPolyhedron::from_points(points);
  ASSERT_FALSE(hull.ok());
  EXPECT_NE(hull.error().find("coplanar"), std::string::npos) << hull.error();
}

TEST(ConvexPolyhedron, RejectsDuplicatePointsAndNamesThem) {
  std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
  const auto hull = ConvexPolyhedron::from_points(points);
  ASSERT_FALSE(hull.ok());
  EXPECT_NE(hull.error().find("points 1 and 4"), std::string::npos) << hull.error();
}

TEST(ConvexPolyhedron, RejectsNonFinitePoints) {
  std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}};
  EXPECT_FALSE(ConvexPolyhedron::from_points(points).ok());
}

TEST(ConvexPolyhedron, SupportVertexIsFarthestAlongDirection) {
  const ConvexPolyhedron box = ConvexPolyhedron::box(Vec3(1, 2, 3));
  const Vec3 s = box.vertices()[box.support_vertex(Vec3(1, -1, 1))];
  EXPECT_EQ(s, Vec3(1, -2, 3));
}

TEST(ConvexPolyhedron, ClippingHalvesTheBox) {
  const ConvexPolyhedron box = ConvexPolyhedron::box(Vec3(1, 1, 1));
  const ConvexPolyhedron half = box.clipped(Vec3(0, 0, 1), 0.0);
  ASSERT_FALSE(half.empty());
  expect_valid(half);
  for (const Vec3& v : half.vertices()) EXPECT_LE(v.z(), 1e-15);
  EXPECT_TRUE(box.clipped(Vec3(0, 0, 1), -2.0).empty());
}

TEST(ConvexPolyhedron, TransformedMovesVerticesAndPlanes) {
  const Pose pose{Vec3(1, 2, 3), Quat(Eigen::AngleAxisd(0.7, Vec3(0, 1, 1).normalized()))};
  const ConvexPolyhedron moved = ConvexPolyhedron::box(Vec3(1, 2, 0.5)).transformed(pose);
  expect_valid(moved);
}

}  // namespace
}  // namespace oba
