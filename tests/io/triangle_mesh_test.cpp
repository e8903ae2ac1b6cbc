#include "oba/io/triangle_mesh.h"

#include <gtest/gtest.h>

#include <map>
#include <numbers>
#include <random>

#include "oba/geometry/mass_properties.h"

namespace oba {
namespace {

// Signed volume by the divergence theorem: positive when every triangle turns
// counter-clockwise seen from outside.
double enclosed_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    v += m.positions[m.indices[t]].dot(m.positions[m.indices[t + 1]].cross(m.positions[m.indices[t + 2]])) / 6.0;
  }
  return v;
}

// Every triangle faces the way its vertex normals say, and they are unit.
void expect_outward(const TriangleMesh& m, double min_cosine) {
  ASSERT_EQ(m.positions.size(), m.normals.size());
  ASSERT_EQ(m.indices.size() % 3, 0u);
  for (const Vec3& n : m.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const Vec3& a = m.positions[m.indices[t]];
    const Vec3 g = (m.positions[m.indices[t + 1]] - a).cross(m.positions[m.indices[t + 2]] - a);
    ASSERT_GT(g.norm(), 0.0) << "degenerate triangle " << t / 3;
    for (int k = 0; k < 3; ++k) EXPECT_GT(g.normalized().dot(m.normals[m.indices[t + k]]), min_cosine);
  }
}

TEST(TriangleMesh, PolyhedraAreFlatShadedAndEncloseTheirVolume) {
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss;
  std::vector<Vec3> cloud;
  for (int i = 0; i < 40; ++i) cloud.push_back(Vec3(gauss(rng), gauss(rng), 0.5 * gauss(rng)));
  Result<ConvexPolyhedron> hull = ConvexPolyhedron::from_points(cloud);
  ASSERT_TRUE(hull.ok()) << hull.error();
  for (const ConvexPolyhedron& p :
       {ConvexPolyhedron::box(Vec3(0.5, 1.0, 1.5)), ConvexPolyhedron::prism(7, 0.8, 0.3), hull.value()}) {
    const TriangleMesh m = polyhedron_mesh(p);
    size_t corners = 0, triangles = 0;
    for (const PolyhedronFace& f : p.faces()) {
      corners += f.vertices.size();
      triangles += f.vertices.size() - 2;
    }
    EXPECT_EQ(m.positions.size(), corners);  // one copy of a vertex per face it is on
    EXPECT_EQ(m.indices.size(), 3 * triangles);
    const double volume = polyhedron_moments(p).volume;
    EXPECT_NEAR(enclosed_volume(m), volume, 1e-12 * volume);
    expect_outward(m, 1.0 - 1e-9);  // each triangle lies in its face's plane
  }
}

TEST(TriangleMesh, SphereIsClosedOnTheSphereAndFacesOut) {
  const Vec3 c(0.3, -1.0, 2.0);
  const double r = 0.7;
  const int segments = 24, rings = 12;
  const TriangleMesh m = sphere_mesh(c, r, segments, rings);
  EXPECT_EQ(m.positions.size(), static_cast<size_t>(2 + (rings - 1) * segments));
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR((m.positions[i] - c).norm(), r, 1e-12);
    EXPECT_LE((m.normals[i] - (m.positions[i] - c) / r).norm(), 1e-12);
  }
  // Closed and consistently oriented: each directed edge once, its reverse once.
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) ++edges[{m.indices[t + k], m.indices[t + (k + 1) % 3]}];
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
  }
  // Inscribed in the ball: a little less than its volume.
  const double ball = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double volume = enclosed_volume(m);  // a closed surface: its offset centre changes nothing
  EXPECT_LT(volume, ball);
  EXPECT_GT(volume, 0.95 * ball);
  expect_outward(m, 0.9);
}

TEST(TriangleMesh, PartMeshPicksTheKind) {
  EXPECT_EQ(part_mesh(ConvexPart::make_sphere(Vec3::Zero(), 1.0)).positions.size(), 2u + 15u * 32u);
  EXPECT_EQ(part_mesh(ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3::Ones()))).positions.size(), 24u);
}

}  // namespace
}  // namespace oba
