#include "oba/geometry/mass_properties.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "oba/geometry/shape.h"

namespace oba {
namespace {

// Compares to 1e-9 relative to the scale of the expected tensor.
void expect_tensor_near(const Mat3& actual, const Mat3& expected) {
  const double scale = expected.norm();
  EXPECT_LE((actual - expected).norm(), 1e-9 * scale) << "actual\n" << actual << "\nexpected\n" << expected;
}

Mat3 box_inertia(double mass, const Vec3& size) {
  return mass / 12.0 *
         Vec3(size.y() * size.y() + size.z() * size.z(), size.x() * size.x() + size.z() * size.z(),
              size.x() * size.x() + size.y() * size.y())
             .asDiagonal()
             .toDenseMatrix();
}

TEST(MassProperties, BoxMatchesClosedForm) {
  const Vec3 half(0.5, 1.0, 1.5);
  const double density = 800.0;
  const MassProperties p = mass_properties(polyhedron_moments(ConvexPolyhedron::box(half)), density);
  const double mass = density * 8.0 * half.prod();
  EXPECT_NEAR(p.mass, mass, 1e-9 * mass);
  EXPECT_LE(p.center.norm(), 1e-12);
  expect_tensor_near(p.inertia, box_inertia(mass, 2.0 * half));
}

TEST(MassProperties, RotatedOffsetBoxMatchesRotatedTensor) {
  const Vec3 half(0.5, 1.0, 1.5);
  const Pose pose{Vec3(3, -2, 1), Quat(Eigen::AngleAxisd(0.9, Vec3(1, 1, 0).normalized()))};
  const MassProperties p = mass_properties(polyhedron_moments(ConvexPolyhedron::box(half).transformed(pose)), 2.0);
  const double mass = 2.0 * 8.0 * half.prod();
  EXPECT_NEAR(p.mass, mass, 1e-9 * mass);
  EXPECT_LE((p.center - pose.position).norm(), 1e-9);
  const Mat3 r = pose.rotation();
  expect_tensor_near(p.inertia, r * box_inertia(mass, 2.0 * half) * r.transpose());
}

TEST(MassProperties, PrismMatchesClosedForm) {
  // A regular n-gon of circumradius R, summed over its n isosceles triangles:
  // area n R² sin(2π/n)/2 and polar second moment J = n R⁴ sin(2π/n)(2 + cos(2π/n))/12,
  // split equally between the x and y axes by symmetry.
  const int n = 6;
  const double radius = 0.8, half_height = 0.3, density = 1.5;
  const double area = n * radius * radius * std::sin(2 * std::numbers::pi / n) / 2.0;
  const double polar = n * std::pow(radius, 4) * std::sin(2 * std::numbers::pi / n) *
                       (2.0 + std::cos(2 * std::numbers::pi / n)) / 12.0;
  const double h = 2.0 * half_height;
  const double mass = density * area * h;
  const double izz = density * h * polar;
  const double ixx = density * h * polar / 2.0 + mass * h * h / 12.0;
  const MassProperties p = mass_properties(polyhedron_moments(ConvexPolyhedron::prism(n, radius, half_height)), density);
  EXPECT_NEAR(p.mass, mass, 1e-9 * mass);
  expect_tensor_near(p.inertia, Vec3(ixx, ixx, izz).asDiagonal().toDenseMatrix());
}

TEST(MassProperties, SphereMatchesClosedForm) {
  const double r = 0.7, density = 800.0;
  const MassProperties p = mass_properties(sphere_moments(Vec3(1, 2, 3), r), density);
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(p.mass, mass, 1e-9 * mass);
  EXPECT_LE((p.center - Vec3(1, 2, 3)).norm(), 1e-12);
  expect_tensor_near(p.inertia, 0.4 * mass * r * r * Mat3::Identity());
}

TEST(MassProperties, CompoundOfDisjointPartsUsesParallelAxes) {
  // Two unit cubes side by side form a 2x1x1 box.
  std::vector<ConvexPart> parts;
  parts.push_back(ConvexPart::make_polyhedron(
      ConvexPolyhedron::box(Vec3(0.5, 0.5, 0.5)).transformed(Pose{Vec3(-0.5, 0, 0), Quat::Identity()})));
  parts.push_back(ConvexPart::make_polyhedron(
      ConvexPolyhedron::box(Vec3(0.5, 0.5, 0.5)).transformed(Pose{Vec3(0.5, 0, 0), Quat::Identity()})));
  const auto shape = Shape::build(parts);
  ASSERT_TRUE(shape.ok()) << shape.error();
  const MassProperties p = shape.value().mass_properties(3.0);
  EXPECT_NEAR(p.mass, 6.0, 6e-9);
  expect_tensor_near(p.inertia, box_inertia(6.0, Vec3(2, 1, 1)));
  EXPECT_NEAR(shape.value().diameter(), std::sqrt(6.0), 1e-12);
}

TEST(MassProperties, CompoundOfCrossingBoxesCountsOverlapOnce) {
  // A jack: three 3x1x1 boxes along the axes. Its union is 7 unit cubes
  // (a centre cube and six arms), whose inertia is known in closed form.
  std::vector<ConvexPart> parts;
  parts.push_back(ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(1.5, 0.5, 0.5))));
  parts.push_back(ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 1.5, 0.5))));
  parts.push_back(ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 0.5, 1.5))));
  const auto shape = Shape::build(parts);
  ASSERT_TRUE(shape.ok()) << shape.error();
  EXPECT_NEAR(shape.value().volume(), 7.0, 7e-9);
  // Unit cube about its centre: 1/6 each axis. An arm at distance 1 along x
  // adds 1 to Iyy and Izz. Per axis: 7 cubes · 1/6 + 4 arms off that axis · 1.
  const double axis = 7.0 / 6.0 + 4.0;
  expect_tensor_near(shape.value().mass_properties(1.0).inertia, axis * Mat3::Identity());
}

TEST(MassProperties, CompoundMovesBodyFrameToCentreOfMass) {
  std::vector<ConvexPart> parts;
  parts.push_back(ConvexPart::make_polyhedron(
      ConvexPolyhedron::box(Vec3(0.5, 0.5, 0.5)).transformed(Pose{Vec3(2, 0, 0), Quat::Identity()})));
  parts.push_back(ConvexPart::make_sphere(Vec3(-2, 0, 0), 0.5));
  const auto shape = Shape::build(parts);
  ASSERT_TRUE(shape.ok()) << shape.error();
  const double vs = 4.0 / 3.0 * std::numbers::pi * 0.125;
  const double expected_x = (2.0 * 1.0 - 2.0 * vs) / (1.0 + vs);
  EXPECT_NEAR(shape.value().center_of_mass().x(), expected_x, 1e-12);
  EXPECT_NEAR(shape.value().parts()[1].center.x(), -2.0 - expected_x, 1e-12);
}

TEST(MassProperties, RejectsSphereOverlappingAnotherPart) {
  std::vector<ConvexPart> parts;
  parts.push_back(ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 0.5, 0.5))));
  parts.push_back(ConvexPart::make_sphere(Vec3(0.6, 0, 0), 0.5));
  const auto shape = Shape::build(parts);
  ASSERT_FALSE(shape.ok());
  EXPECT_NE(shape.error().find("overlap"), std::string::npos);
}

}  // namespace
}  // namespace oba
