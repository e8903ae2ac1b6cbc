// A convex part read from a mesh file (OBJ or STL): the points whose convex
// hull the simulation uses, and the volume the part's own faces enclose.
//
// The two volumes differ when the part is not convex: its hull then fills in
// the hollows (an L-shaped block becomes a wedge, a third heavier), and the
// loader warns (docs/scene-format.md, "Mesh files").
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "oba/geometry/types.h"
#include "oba/util/result.h"

namespace oba::scene {

struct MeshPart {
  std::string name;  // the OBJ object or group, the STL solid
  int line = 0;      // where the part starts, for messages (0 in a binary STL file, which has no lines)
  std::vector<Vec3> points;
  // The volume inside the part's faces, when they close a surface (every edge
  // crossed once each way); none for point clouds and open surfaces.
  std::optional<double> enclosed_volume;
};

// Polygons given as indices into a file's vertex list.
struct MeshFaces {
  std::vector<int> corners;  // all faces' vertex indices, one face after another
  std::vector<int> sizes;    // corners per face, at least 3

  void add(const std::vector<int>& face);
  bool empty() const { return sizes.empty(); }
};

// Mesh files larger than this are refused rather than read into memory.
inline constexpr std::uintmax_t kMaxMeshBytes = 256u << 20;

// The part made of the vertices `faces` use, merged where they coincide, with
// the volume the faces enclose.
MeshPart make_mesh_part(std::string name, int line, const std::vector<Vec3>& vertices, const MeshFaces& faces);

// A part of points alone (an OBJ file without faces), merged where they coincide.
MeshPart make_point_cloud_part(std::string name, int line, const std::vector<Vec3>& points);

// The bytes of the mesh file at `path`, or why not, as "<display_name>: <reason>";
// refuses anything that is not a regular file of at most kMaxMeshBytes.
// `format` ("OBJ", "STL") names the kind of file in the size message.
Result<std::string> read_mesh_file(const std::filesystem::path& path, const std::string& display_name,
                                   std::string_view format);

// For the text formats: splits off the next word (separated by spaces or tabs)
// of `line`, empty at its end.
std::string_view next_word(std::string_view& line);
// `line` without leading and trailing white space.
std::string_view trim(std::string_view line);
// Reads a vertex coordinate: a finite number within ±1e6 m (a leading '+' is
// allowed). Returns why `word` is not one, or nothing.
std::optional<std::string> parse_coordinate(std::string_view word, double& out);

}  // namespace oba::scene
