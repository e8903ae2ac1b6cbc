// Wavefront OBJ parts: one convex part per object or group.
#include "oba/scene/obj_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "scene_test_util.h"

namespace oba::scene {
namespace {

using ::testing::HasSubstr;

std::string parse_error(const std::string& text) {
  Result<std::vector<MeshPart>> parts = parse_obj(text, "m.obj");
  return parts.ok() ? std::string("OK") : parts.error();
}

TEST(ObjFile, ObjectsWithFacesAreParts) {
  Result<std::vector<MeshPart>> parts = read_obj_file(test::kDataDir + "/two_cubes.obj", "two_cubes.obj");
  ASSERT_TRUE(parts.ok()) << parts.error();
  ASSERT_EQ(parts.value().size(), 2u);
  EXPECT_EQ(parts.value()[0].name, "left");
  EXPECT_EQ(parts.value()[0].line, 4);
  EXPECT_EQ(parts.value()[1].name, "right");
  // The right cube's 24 written corners are 8 distinct points.
  for (const MeshPart& part : parts.value()) EXPECT_EQ(part.points.size(), 8u) << part.name;
  const auto& right = parts.value()[1].points;
  EXPECT_TRUE(std::all_of(right.begin(), right.end(), [](const Vec3& p) { return p.x() == 2 || p.x() == 3; }));
}

TEST(ObjFile, WithoutFacesEachObjectOwnsItsVertices) {
  Result<std::vector<MeshPart>> parts = read_obj_file(test::kDataDir + "/point_clouds.obj", "point_clouds.obj");
  ASSERT_TRUE(parts.ok()) << parts.error();
  ASSERT_EQ(parts.value().size(), 2u);
  EXPECT_EQ(parts.value()[0].points.size(), 4u);
  EXPECT_EQ(parts.value()[1].name, "far");
  EXPECT_EQ(parts.value()[1].points.size(), 5u);
}

TEST(ObjFile, FacesSelectTheirVerticesOnly) {
  // The group uses three of the four earlier vertices and one of its own.
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 9 9 9\ng tri\nv 0 0 1\nf 1 2 3\nf 1 2 -1\n";
  Result<std::vector<MeshPart>> parts = parse_obj(text, "m.obj");
  ASSERT_TRUE(parts.ok()) << parts.error();
  ASSERT_EQ(parts.value().size(), 1u);
  EXPECT_EQ(parts.value()[0].name, "tri");
  EXPECT_EQ(parts.value()[0].points.size(), 4u);
}

TEST(ObjFile, WindowsLineEndingsAndComments) {
  Result<std::vector<MeshPart>> parts = parse_obj("o a # first\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 0 0 1\r\n", "m.obj");
  ASSERT_TRUE(parts.ok()) << parts.error();
  EXPECT_EQ(parts.value()[0].name, "a");
  EXPECT_EQ(parts.value()[0].points.size(), 4u);
}

TEST(ObjFile, ErrorsNameTheLine) {
  EXPECT_EQ(parse_error("v 0 0 0\nv 1 x 0\n"), "m.obj:2: 'x' is not a finite number");
  EXPECT_EQ(parse_error("v 0 0 nan\n"), "m.obj:1: 'nan' is not a finite number");
  EXPECT_EQ(parse_error("v 0 0 1e400\n"), "m.obj:1: '1e400' is not a finite number");
  EXPECT_EQ(parse_error("v 0 0 2e6\n"), "m.obj:1: coordinate 2e6 is beyond ±1e6 m");
  EXPECT_EQ(parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n"),
            "m.obj:5: face refers to vertex 4 but 3 vertices are defined so far");
  EXPECT_EQ(parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 0 2\n"),
            "m.obj:4: '0' is not a vertex reference (1-based, or negative from the end)");
  EXPECT_EQ(parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n"),
            "m.obj:4: face refers to vertex -4 but 3 vertices are defined so far");
  EXPECT_EQ(parse_error("v 0 0 0\nv 1 0 0\nf 1 2\n"), "m.obj:3: a face needs at least 3 vertices, got 2");
  EXPECT_EQ(parse_error("# nothing\n"), "m.obj: no vertices: an OBJ file needs at least one part");
}

TEST(ObjFile, RefusesWhatIsNotARegularFile) {
  EXPECT_EQ(read_obj_file(test::kDataDir, "data").error(), "data: not a regular file");
  EXPECT_EQ(read_obj_file(test::kDataDir + "/none.obj", "none.obj").error(), "none.obj: no such file");
}

}  // namespace
}  // namespace oba::scene
