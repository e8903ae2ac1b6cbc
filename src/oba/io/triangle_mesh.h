// Triangle meshes of convex parts, for drawing them (the .glb of `oba run`).
#pragma once

#include <cstdint>
#include <vector>

#include "oba/geometry/convex_part.h"
#include "oba/geometry/types.h"

namespace oba {

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;       // unit, one per position
  std::vector<uint32_t> indices;   // three per triangle, counter-clockwise seen from outside
};

// A polyhedron, flat shaded: each face has its own copies of its vertices, all
// carrying the face normal, and is split into a fan of triangles (the faces
// are convex).
TriangleMesh polyhedron_mesh(const ConvexPolyhedron& polyhedron);

// A UV sphere: `rings` bands of latitude between the poles about the z axis,
// `segments` meridians, vertices on the sphere, smooth (radial) normals.
TriangleMesh sphere_mesh(const Vec3& center, double radius, int segments = 32, int rings = 16);

// The mesh of one part in its body's coordinates.
TriangleMesh part_mesh(const ConvexPart& part);

}  // namespace oba
