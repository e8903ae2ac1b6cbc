// Convex parts from a Wavefront OBJ file: each object (`o`) or group (`g`)
// is one part, and the part is the convex hull of its points.
//
// Only geometry matters: `v` lines give points and `f` lines say which points
// belong to the current object or group. Everything else (normals, texture
// coordinates, materials, smoothing) is skipped. A file without any face is
// read as point clouds: each object or group then owns the `v` lines written
// while it was current. Points closer than the hull's duplicate tolerance are
// merged, since exporters repeat a corner once per face for split normals.
// A part whose faces close a surface also has the volume they enclose.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "oba/scene/mesh_part.h"
#include "oba/util/result.h"

namespace oba::scene {

// The parts of `text`, or the first problem as "<display_name>:<line>: <reason>".
// Parts without any point are dropped; a file with no part at all is an error.
Result<std::vector<MeshPart>> parse_obj(std::string_view text, const std::string& display_name);

// Reads and parses a file; refuses anything that is not a regular file of at
// most kMaxMeshBytes.
Result<std::vector<MeshPart>> read_obj_file(const std::filesystem::path& path, const std::string& display_name);

}  // namespace oba::scene
