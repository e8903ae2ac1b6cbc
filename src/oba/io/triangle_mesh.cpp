#include "oba/io/triangle_mesh.h"

#include <cmath>
#include <numbers>

namespace oba {

TriangleMesh polyhedron_mesh(const ConvexPolyhedron& polyhedron) {
  TriangleMesh mesh;
  const std::vector<Vec3>& vertices = polyhedron.vertices();
  for (const PolyhedronFace& face : polyhedron.faces()) {
    const uint32_t first = static_cast<uint32_t>(mesh.positions.size());
    for (int v : face.vertices) {
      mesh.positions.push_back(vertices[static_cast<size_t>(v)]);
      mesh.normals.push_back(face.normal);
    }
    for (uint32_t k = 1; k + 1 < face.vertices.size(); ++k) {
      mesh.indices.insert(mesh.indices.end(), {first, first + k, first + k + 1});
    }
  }
  return mesh;
}

TriangleMesh sphere_mesh(const Vec3& center, double radius, int segments, int rings) {
  TriangleMesh mesh;
  auto add = [&](const Vec3& n) {
    mesh.positions.push_back(center + radius * n);
    mesh.normals.push_back(n);
  };
  const uint32_t s = static_cast<uint32_t>(segments);
  // North pole, then rings 1 .. rings-1 of `segments` vertices each, then the south pole.
  add(Vec3::UnitZ());
  for (int i = 1; i < rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / segments;
      add(Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  add(-Vec3::UnitZ());
  const uint32_t south = static_cast<uint32_t>(mesh.positions.size() - 1);
  auto ring_vertex = [s](int ring, uint32_t j) { return 1 + static_cast<uint32_t>(ring - 1) * s + j % s; };

  // Seen from outside, counter-clockwise runs towards increasing φ on the way
  // down from the north pole.
  for (uint32_t j = 0; j < s; ++j) mesh.indices.insert(mesh.indices.end(), {0, ring_vertex(1, j), ring_vertex(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (uint32_t j = 0; j < s; ++j) {
      const uint32_t a = ring_vertex(i, j), b = ring_vertex(i, j + 1);
      const uint32_t c = ring_vertex(i + 1, j), d = ring_vertex(i + 1, j + 1);
      mesh.indices.insert(mesh.indices.end(), {a, c, d, a, d, b});
    }
  }
  for (uint32_t j = 0; j < s; ++j) {
    mesh.indices.insert(mesh.indices.end(), {south, ring_vertex(rings - 1, j + 1), ring_vertex(rings - 1, j)});
  }
  return mesh;
}

TriangleMesh part_mesh(const ConvexPart& part) {
  return part.is_sphere() ? sphere_mesh(part.center, part.radius) : polyhedron_mesh(part.polyhedron);
}

}  // namespace oba
