// Mesh files as shapes: STL (ASCII and binary) read as the same parts as
// OBJ, their errors, and the warning for a part that is not convex.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "oba/geometry/convex_polyhedron.h"
#include "oba/io/triangle_mesh.h"
#include "oba/scene/scene_loader.h"
#include "oba/scene/stl_file.h"
#include "scene_test_util.h"

namespace oba {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

// A triangle soup: three corners per triangle, wound counter-clockwise seen
// from outside.
using Triangles = std::vector<std::array<Vec3, 3>>;

Triangles triangles_of(const TriangleMesh& mesh) {
  Triangles t;
  for (size_t i = 0; i < mesh.indices.size(); i += 3) {
    t.push_back({mesh.positions[mesh.indices[i]], mesh.positions[mesh.indices[i + 1]],
                 mesh.positions[mesh.indices[i + 2]]});
  }
  return t;
}

Triangles hull_triangles(const std::vector<Vec3>& points) {
  Result<ConvexPolyhedron> hull = ConvexPolyhedron::from_points(points);
  EXPECT_TRUE(hull.ok());
  return triangles_of(polyhedron_mesh(hull.value()));
}

// Two convex parts; every coordinate is a float32 exactly, for binary STL.
Triangles cube() {
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1 ? 1.25 : 0, i & 2 ? 0.75 : 0, i & 4 ? 0.5 : 0);
  return hull_triangles(corners);
}
Triangles roof() {
  return hull_triangles({{0, 0, 0.5}, {1.25, 0, 0.5}, {0, 0.75, 0.5}, {1.25, 0.75, 0.5}, {0.625, 0.375, 1.125}});
}

std::string dir() {
  const std::string d = ::testing::TempDir() + "oba_mesh_file_test";
  std::filesystem::create_directories(d);
  return d;
}

void write(const std::string& name, const std::string& bytes) {
  std::ofstream(dir() + "/" + name, std::ios::binary) << bytes;
}

std::string number(double x) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

std::string obj_text(const std::vector<std::pair<std::string, Triangles>>& parts) {
  std::string text;
  int next = 1;
  for (const auto& [name, triangles] : parts) {
    text += "o " + name + "\n";
    for (const auto& t : triangles) {
      for (const Vec3& p : t) text += "v " + number(p.x()) + " " + number(p.y()) + " " + number(p.z()) + "\n";
      text += "f " + std::to_string(next) + " " + std::to_string(next + 1) + " " + std::to_string(next + 2) + "\n";
      next += 3;
    }
  }
  return text;
}

std::string ascii_stl(const std::vector<std::pair<std::string, Triangles>>& parts) {
  std::string text;
  for (const auto& [name, triangles] : parts) {
    text += "solid " + name + "\n";
    for (const auto& t : triangles) {
      text += "  facet normal 0 0 0\n    outer loop\n";
      for (const Vec3& p : t) text += "      vertex " + number(p.x()) + " " + number(p.y()) + " " + number(p.z()) + "\n";
      text += "    endloop\n  endfacet\n";
    }
    text += "endsolid " + name + "\n";
  }
  return text;
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}

// The header starts with "solid", as many exporters write it: the length
// alone says the file is binary.
std::string binary_stl(const Triangles& triangles) {
  std::string out = "solid written by oba's tests";
  out.resize(80, ' ');
  put_u32(out, static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    for (int i = 0; i < 3; ++i) put_u32(out, 0);  // the normal, which readers ignore
    for (const Vec3& p : t) {
      for (int i = 0; i < 3; ++i) put_u32(out, std::bit_cast<std::uint32_t>(static_cast<float>(p[i])));
    }
    out += std::string(2, '\0');
  }
  return out;
}

Result<LoadedScene> load_with_shape(const json& shape) {
  json s = test::minimal_scene();
  json named = shape;
  named["name"] = "mesh";
  s["shapes"].push_back(named);
  s["bodies"].push_back({{"name", "m"}, {"shape", "mesh"}, {"material", "wood"}, {"position", {10, 0, 0}}});
  return read_scene_text(s.dump(), dir(), "t.json");
}

const Body& mesh_body(const World& w) {
  return *std::find_if(w.bodies.begin(), w.bodies.end(), [](const Body& b) { return b.name == "m"; });
}

std::vector<std::vector<Vec3>> sorted_part_vertices(const World& w) {
  std::vector<std::vector<Vec3>> all;
  for (const ConvexPart& part : w.shape_of(mesh_body(w)).parts()) {
    std::vector<Vec3> v = part.polyhedron.vertices();
    std::sort(v.begin(), v.end(), [](const Vec3& a, const Vec3& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    all.push_back(v);
  }
  return all;
}

void expect_same_body(const World& a, const World& b) {
  const Body& x = mesh_body(a);
  const Body& y = mesh_body(b);
  EXPECT_EQ(x.mass, y.mass);
  EXPECT_EQ(x.x, y.x);
  EXPECT_EQ(x.inertia, y.inertia);
  EXPECT_EQ(sorted_part_vertices(a), sorted_part_vertices(b));
}

TEST(MeshFile, StlPartsEqualTheSameMeshInObj) {
  write("house.obj", obj_text({{"cube", cube()}, {"roof", roof()}}));
  write("house.stl", ascii_stl({{"cube", cube()}, {"roof", roof()}}));
  write("cube.stl", binary_stl(cube()));
  write("roof.stl", binary_stl(roof()));
  Result<LoadedScene> obj = load_with_shape({{"type", "obj"}, {"file", "house.obj"}});
  Result<LoadedScene> ascii = load_with_shape({{"type", "stl"}, {"file", "house.stl"}});
  Result<LoadedScene> binary = load_with_shape(
      {{"type", "compound"}, {"parts", {{{"type", "stl"}, {"file", "cube.stl"}}, {{"type", "stl"}, {"file", "roof.stl"}}}}});
  ASSERT_TRUE(obj.ok()) << obj.error();
  ASSERT_TRUE(ascii.ok()) << ascii.error();
  ASSERT_TRUE(binary.ok()) << binary.error();
  // 1.25 × 0.75 × 0.5 plus a pyramid of a third of that base times 0.625, at 800 kg/m³.
  EXPECT_NEAR(mesh_body(obj.value().world).mass, 800 * (1.25 * 0.75 * (0.5 + 0.625 / 3)), 1e-9);
  ASSERT_EQ(sorted_part_vertices(obj.value().world).size(), 2u);
  EXPECT_EQ(sorted_part_vertices(obj.value().world)[1].size(), 5u);
  expect_same_body(obj.value().world, ascii.value().world);
  expect_same_body(obj.value().world, binary.value().world);
  EXPECT_TRUE(obj.value().warnings.empty());
  EXPECT_TRUE(ascii.value().warnings.empty());
  EXPECT_TRUE(binary.value().warnings.empty());

  Result<std::vector<scene::MeshPart>> parts = scene::read_stl_file(dir() + "/house.stl", "house.stl");
  ASSERT_TRUE(parts.ok()) << parts.error();
  ASSERT_EQ(parts.value().size(), 2u);
  EXPECT_EQ(parts.value()[1].name, "roof");
  // After the cube's solid line, its facets of 7 lines each and its endsolid.
  EXPECT_EQ(parts.value()[1].line, 1 + 7 * static_cast<int>(cube().size()) + 1 + 1);
  // A binary part is named after its file.
  EXPECT_EQ(scene::read_stl_file(dir() + "/roof.stl", "roof.stl").value()[0].name, "roof");
}

std::string stl_error(const std::string& bytes) {
  Result<std::vector<scene::MeshPart>> parts = scene::parse_stl(bytes, "m.stl");
  return parts.ok() ? std::string("OK") : parts.error();
}

TEST(MeshFile, MalformedStlSaysWhereAndWhy) {
  const std::string binary = binary_stl(cube());
  EXPECT_EQ(stl_error(binary.substr(0, 84 + 50 * 5 + 20)),
            "m.stl: binary STL cut short: its header says 12 triangles, 684 bytes, but the file has 354 "
            "(it ends in triangle 6)");
  EXPECT_EQ(stl_error("\x01\x02" + binary.substr(2) + "xx"),
            "m.stl: binary STL of the wrong length: its header says 12 triangles, 684 bytes, but the file has 686");
  std::string nan_corner = binary;
  const std::uint32_t nan = std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN());
  std::string nan_bytes;
  put_u32(nan_bytes, nan);
  nan_corner.replace(84 + 50 * 2 + 12 + 12 + 4, 4, nan_bytes);  // triangle 3, corner 2, y
  EXPECT_EQ(stl_error(nan_corner), "m.stl: triangle 3, corner 2: coordinate nan is not a finite number within ±1e6 m");
  EXPECT_EQ(stl_error("hello"),
            "m.stl: not an STL file: it is not text starting with 'solid' (ASCII) and has 5 bytes, fewer than the 84 of a "
            "binary header");

  const std::string ascii = ascii_stl({{"cube", cube()}});
  std::string bad_number = ascii;
  bad_number.replace(bad_number.find("vertex ") + 7, 1, "x");
  EXPECT_THAT(stl_error(bad_number), HasSubstr("m.stl:4: 'x"));
  EXPECT_THAT(stl_error(bad_number), HasSubstr("' is not a finite number"));
  EXPECT_EQ(stl_error("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n"),
            "m.stl:5: a vertex needs 3 coordinates, got 2");
  EXPECT_EQ(stl_error("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"),
            "m.stl:6: a facet needs 3 vertices, got 2");
  EXPECT_EQ(stl_error("solid a\nfacet normal 0 0 1\nvertex 0 0 0\n"), "m.stl:3: expected 'outer loop', got 'vertex'");
  EXPECT_EQ(stl_error("solid a\nfoo\n"), "m.stl:2: expected 'facet normal X Y Z' or 'endsolid', got 'foo'");
  EXPECT_EQ(stl_error(ascii.substr(0, ascii.size() / 2)).substr(0, 6), "m.stl:");
  EXPECT_THAT(stl_error(ascii.substr(0, ascii.rfind("endsolid"))),
              HasSubstr(": the file ends inside solid 'cube' (line 1): 'endsolid' is missing"));
  EXPECT_EQ(stl_error("solid empty\nendsolid empty\n"), "m.stl: no facets: an STL file needs at least one triangle");
  // Through the loader, the error names the scene entry and the file.
  write("broken.stl", binary.substr(0, 100));
  Result<LoadedScene> loaded = load_with_shape({{"type", "stl"}, {"file", "broken.stl"}});
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(loaded.error(), HasSubstr("t.json:/shapes/2/file: " + dir() + "/broken.stl: binary STL cut short"));
}

TEST(MeshFile, DamagedStlLoadsOrFailsWithItsName) {
  // Seeded byte flips and cuts of both forms: never a crash, and every error
  // names the file.
  const std::string inputs[] = {ascii_stl({{"cube", cube()}, {"roof", roof()}}), binary_stl(roof())};
  std::mt19937_64 rng(20240601);
  int failed = 0;
  for (int i = 0; i < 400; ++i) {
    std::string bytes = inputs[i % 2];
    if (i % 4 < 2) {
      bytes.resize(std::uniform_int_distribution<size_t>(0, bytes.size())(rng));
    } else {
      for (int k = 0; k < 4; ++k) {
        bytes[std::uniform_int_distribution<size_t>(0, bytes.size() - 1)(rng)] = static_cast<char>(rng() & 0xff);
      }
    }
    Result<std::vector<scene::MeshPart>> parts = scene::parse_stl(bytes, "m.stl");
    if (parts.ok()) {
      for (const scene::MeshPart& part : parts.value()) EXPECT_FALSE(part.points.empty());
    } else {
      ++failed;
      EXPECT_EQ(parts.error().rfind("m.stl", 0), 0u) << parts.error();
    }
  }
  EXPECT_GT(failed, 100);
}

// An L-shaped block, 1 × 0.4 × 1.2 m, as one closed surface: its profile in
// the xz plane swept along y. The hull adds the triangle between the arms.
std::string l_block_obj(const std::string& name) {
  const double profile[6][2] = {{0, 0}, {1, 0}, {1, 0.4}, {0.4, 0.4}, {0.4, 1.2}, {0, 1.2}};
  std::string text = "o " + name + "\n";
  for (double y : {0.0, 0.4}) {
    for (const auto& p : profile) text += "v " + number(p[0]) + " " + number(y) + " " + number(p[1]) + "\n";
  }
  text += "f 1 2 3 4 5 6\nf 12 11 10 9 8 7\n";
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    text += "f " + std::to_string(i + 1) + " " + std::to_string(i + 7) + " " + std::to_string(j + 7) + " " +
            std::to_string(j + 1) + "\n";
  }
  return text;
}

TEST(MeshFile, APartThatIsNotConvexWarnsWithTheVolumeItsHullAdds) {
  write("l.obj", l_block_obj("l_block"));
  Result<LoadedScene> loaded = load_with_shape({{"type", "obj"}, {"file", "l.obj"}, {"scale", 2}});
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  // The simulation keeps the hull: (1 × 1.2 − 0.6 × 0.8 / 2) × 0.4 m³, scaled by 2³.
  EXPECT_NEAR(mesh_body(loaded.value().world).mass, 800 * 8 * 0.384, 1e-9);
  ASSERT_EQ(loaded.value().warnings.size(), 1u);
  const SceneWarning& w = loaded.value().warnings[0];
  EXPECT_EQ(w.pointer, "/shapes/2/file");
  EXPECT_EQ(w.message, dir() + "/l.obj: part 'l_block' (line 1) is not convex: it is simulated as its convex hull, "
                       "which adds 0.768 m³ (33.3%) to its 2.304 m³ and as much mass; split it into convex parts "
                       "(objects or groups in an OBJ file, solids in an STL file; docs/scene-format.md, Mesh files)");

  // The bundled L-block, already split into two convex parts, does not warn.
  Result<LoadedScene> split = load_with_shape({{"type", "obj"}, {"file", OBA_SOURCE_DIR "/scenes/meshes/l_block.obj"}});
  ASSERT_TRUE(split.ok()) << split.error();
  EXPECT_TRUE(split.value().warnings.empty());
  EXPECT_NEAR(mesh_body(split.value().world).mass, 800 * 0.288, 1e-9);
}

TEST(MeshFile, ConvexMeshesWithRoundedCoordinatesDoNotWarn) {
  // A UV sphere written to 6 significant digits, as many exporters do: its
  // faces are no longer exactly planar quads, but it is convex.
  const Triangles sphere = triangles_of(sphere_mesh(Vec3(0.1, 0.2, 0.3), 0.7, 48, 24));
  std::string text = "o ball\n";
  for (const auto& t : sphere) {
    for (const Vec3& p : t) {
      char line[96];
      std::snprintf(line, sizeof line, "v %.6g %.6g %.6g\n", p.x(), p.y(), p.z());
      text += line;
    }
  }
  for (size_t i = 0; i < sphere.size(); ++i) {
    text += "f " + std::to_string(3 * i + 1) + " " + std::to_string(3 * i + 2) + " " + std::to_string(3 * i + 3) + "\n";
  }
  write("ball.obj", text);
  write("ball.stl", ascii_stl({{"ball", sphere}}));
  for (const char* file : {"ball.obj", "ball.stl"}) {
    const std::string type = std::string(file).ends_with(".obj") ? "obj" : "stl";
    Result<LoadedScene> loaded = load_with_shape({{"type", type}, {"file", file}});
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    EXPECT_TRUE(loaded.value().warnings.empty()) << file << ": " << loaded.value().warnings[0].message;
  }
  // The same surface with one corner pushed in is not convex, and says so.
  write("dented.stl", ascii_stl({{"dented", [&] {
                                   Triangles dented = sphere;
                                   for (auto& t : dented) {
                                     for (Vec3& p : t) {
                                       if (p == sphere[0][0]) p = Vec3(0.1, 0.2, 0.3) + 0.5 * (p - Vec3(0.1, 0.2, 0.3));
                                     }
                                   }
                                   return dented;
                                 }()}}));
  Result<LoadedScene> dented = load_with_shape({{"type", "stl"}, {"file", "dented.stl"}});
  ASSERT_TRUE(dented.ok()) << dented.error();
  ASSERT_EQ(dented.value().warnings.size(), 1u);
  EXPECT_THAT(dented.value().warnings[0].message, HasSubstr("dented.stl: part 'dented' (line 1) is not convex"));
}

}  // namespace
}  // namespace oba
