// Contact points of section 3.2 for the configurations the paper names, with
// the contact tolerance varied.
#include "oba/collision/contact_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "reference.h"

namespace oba::collision {
namespace {

const ConvexPart kCube = ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 0.5, 0.5)));
const ConvexPart kSmallCube = ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.3, 0.3, 0.3)));

std::vector<Contact> contacts_of(const ConvexPart& a, const Pose& pa, const ConvexPart& b, const Pose& pb,
                                 double tolerance) {
  PairCache cache;
  NarrowPhaseScratch scratch;
  ContactScratch cs;
  const PlacedPart A(a, pa, 0, 0), B(b, pb, 1, 0);
  const SeparatingPlane plane = separating_plane(A, B, cache, scratch);
  std::vector<Contact> out;
  const int count = find_contact_points(A, B, plane, tolerance, cs, out);
  EXPECT_EQ(count, static_cast<int>(out.size()));
  for (const Contact& c : out) {
    // The frame is right-handed and orthonormal; the point is on the plane.
    EXPECT_NEAR(c.n.norm(), 1.0, 1e-14);
    EXPECT_NEAR(c.nx.norm(), 1.0, 1e-14);
    EXPECT_NEAR(c.n.dot(c.nx), 0.0, 1e-14);
    EXPECT_NEAR((c.ny - c.n.cross(c.nx)).norm(), 0.0, 1e-14);
    EXPECT_NEAR(c.n.dot(c.point), plane.d, 1e-12);
    EXPECT_EQ(c.body_a, 0);
    EXPECT_EQ(c.body_b, 1);
    EXPECT_DOUBLE_EQ(c.separation, plane.distance);
    // Inside both parts' slabs around the plane (within the tolerance) and,
    // projected, inside each part's footprint: no point off the bodies.
    for (const auto* p : {&a, &b}) {
      if (p->is_sphere()) continue;
      const Pose& pose = p == &a ? pa : pb;
      const Vec3 local = pose.apply_inverse(c.point);
      for (const PolyhedronFace& f : p->polyhedron.faces()) {
        // Faces whose normal is not (anti)parallel to n bound the footprint.
        if (std::abs(pose.rotate(f.normal).dot(c.n)) > 1.0 - 1e-9) continue;
        EXPECT_LE(f.normal.dot(local) - f.offset, tolerance + 1e-9);
      }
    }
  }
  return out;
}

Pose above(double z, const Quat& q = Quat::Identity()) { return Pose{Vec3(0, 0, z), q}; }

TEST(ContactPoints, RotatedCubeOnCubeGivesEight) {
  for (double tolerance : {1e-6, 1e-3, 1e-2}) {
    for (double angle : {0.3, std::numbers::pi / 4, 1.2}) {
      const Quat q(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
      const auto c = contacts_of(kCube, Pose{}, kCube, above(1.0, q), tolerance);
      EXPECT_EQ(c.size(), 8u) << "tolerance " << tolerance << " angle " << angle;
      for (const Contact& k : c) EXPECT_NEAR(k.point.z(), 0.5, 1e-12);
    }
  }
}

TEST(ContactPoints, AlignedFaceOnFaceGivesFour) {
  for (double tolerance : {1e-6, 1e-3, 1e-2}) {
    // Smaller cube on a larger: its four bottom corners.
    const auto c = contacts_of(kCube, Pose{}, kSmallCube, Pose{Vec3(0.05, -0.1, 0.8), Quat::Identity()}, tolerance);
    ASSERT_EQ(c.size(), 4u);
    for (const Contact& k : c) {
      EXPECT_NEAR(std::abs(k.point.x() - 0.05), 0.3, 1e-12);
      EXPECT_NEAR(std::abs(k.point.y() + 0.1), 0.3, 1e-12);
    }
    // Equal cubes, exactly aligned: coincident corners count once.
    EXPECT_EQ(contacts_of(kCube, Pose{}, kCube, above(1.0), tolerance).size(), 4u);
    // Offset equal cubes: the overlap rectangle.
    EXPECT_EQ(contacts_of(kCube, Pose{}, kCube, Pose{Vec3(0.4, 0.3, 1.0), Quat::Identity()}, tolerance).size(), 4u);
  }
}

TEST(ContactPoints, EdgeOnFaceGivesTwo) {
  const Quat q(Eigen::AngleAxisd(std::numbers::pi / 4, Vec3::UnitX()));
  for (double tolerance : {1e-6, 1e-3, 1e-2}) {
    const auto c = contacts_of(kCube, Pose{}, kSmallCube, above(0.5 + 0.3 * std::sqrt(2.0), q), tolerance);
    ASSERT_EQ(c.size(), 2u) << tolerance;
    EXPECT_NEAR(std::abs(c[0].point.x() - c[1].point.x()), 0.6, 1e-12);  // the whole edge
  }
}

TEST(ContactPoints, VertexOnFaceGivesOne) {
  // The cube's diagonal (1, 1, 1) turned onto −z: one corner down.
  const Quat q = Quat::FromTwoVectors(Vec3(1, 1, 1).normalized(), -Vec3::UnitZ());
  for (double tolerance : {1e-6, 1e-3, 1e-2}) {
    const auto c = contacts_of(kCube, Pose{}, kSmallCube, above(0.5 + 0.3 * std::sqrt(3.0), q), tolerance);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR((c[0].point - Vec3(0, 0, 0.5)).norm(), 0.0, 1e-12);
  }
}

TEST(ContactPoints, TiltBelowTheToleranceIsAFaceAboveItAnEdge) {
  // A small cube tilted by θ: its bottom face spans 0.6 sin θ in height.
  const double theta = 1e-4;  // 6e-5 m across the face
  const Quat q(Eigen::AngleAxisd(theta, Vec3::UnitX()));
  const double z = 0.5 + 0.3 * std::cos(theta) + 0.3 * std::sin(theta);  // lowest edge touching
  EXPECT_EQ(contacts_of(kCube, Pose{}, kSmallCube, above(z, q), 1e-3).size(), 4u);
  EXPECT_EQ(contacts_of(kCube, Pose{}, kSmallCube, above(z, q), 1e-6).size(), 2u);
}

TEST(ContactPoints, SphereOnAnythingGivesOne) {
  const ConvexPart ball = ConvexPart::make_sphere(Vec3::Zero(), 0.25);
  for (double tolerance : {1e-6, 1e-3}) {
    const auto on_box = contacts_of(kCube, Pose{}, ball, above(0.75), tolerance);
    ASSERT_EQ(on_box.size(), 1u);
    EXPECT_NEAR((on_box[0].point - Vec3(0, 0, 0.5)).norm(), 0.0, 1e-12);
    const auto under_box = contacts_of(ball, Pose{}, kCube, above(0.75), tolerance);
    ASSERT_EQ(under_box.size(), 1u);
    EXPECT_NEAR((under_box[0].n - Vec3::UnitZ()).norm(), 0.0, 1e-12);
    EXPECT_EQ(contacts_of(ball, Pose{}, ball, Pose{Vec3(0.3, 0.4, 0), Quat::Identity()}, tolerance).size(), 1u);
    // On a box's edge and corner.
    EXPECT_EQ(contacts_of(kCube, Pose{}, ball, Pose{Vec3(0.5, 0, 0.5) + 0.25 * Vec3(1, 0, 1).normalized(), Quat::Identity()}, tolerance).size(), 1u);
  }
}

TEST(ContactPoints, ApartBeyondTheToleranceGivesNone) {
  EXPECT_TRUE(contacts_of(kCube, Pose{}, kCube, above(1.0 + 2e-3), 1e-3).empty());
  EXPECT_EQ(contacts_of(kCube, Pose{}, kCube, above(1.0 + 5e-4, Quat(Eigen::AngleAxisd(0.5, Vec3::UnitZ()))), 1e-3).size(), 8u);
}

TEST(ContactPoints, RandomTouchingPairsGiveBoundedManifolds) {
  // Random polyhedra moved to touch: every pair has 1 to (vertices of the
  // smaller feature polygon sum) contacts, on both bodies.
  std::mt19937_64 rng(21);
  for (int i = 0; i < 300; ++i) {
    const ConvexPart a = ConvexPart::make_polyhedron(reference::random_polyhedron(rng, 12, 1.0));
    const ConvexPart b = ConvexPart::make_polyhedron(reference::random_polyhedron(rng, 12, 1.0));
    const Pose pa{Vec3::Zero(), reference::random_rotation(rng)};
    Pose pb{Vec3(0, 0, 3), reference::random_rotation(rng)};
    PairCache cache;
    NarrowPhaseScratch scratch;
    SeparatingPlane plane = separating_plane(PlacedPart(a, pa), PlacedPart(b, pb), cache, scratch);
    pb.position -= plane.distance * plane.n;  // now touching
    const auto c = contacts_of(a, pa, b, pb, 1e-6);
    EXPECT_GE(c.size(), 1u);
    EXPECT_LE(c.size(), a.polyhedron.vertices().size() + b.polyhedron.vertices().size());
  }
}

}  // namespace
}  // namespace oba::collision
