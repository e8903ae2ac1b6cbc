// Convex parts from a Wavefront OBJ file: each object (`o`) or group (`g`)
// is one part, and the part is the convex hull of its points.
//
// Only geometry matters: `v` lines give points and `f` lines say which points
// belong to the current object or group. Everything else (normals, texture
// coordinates, materials, smoothing) is skipped. A file without any face is
// read as point clouds: each object or group then owns the `v` lines written
// while it was current. Points closer than the hull's duplicate tolerance are
// merged, since exporters repeat a corner once per face for split normals.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "oba/geometry/types.h"
#include "oba/util/result.h"

namespace oba::scene {

struct ObjPart {
  std::string name;  // the `o` or `g` name; "(unnamed)" before the first one
  int line = 0;      // where the part starts, for messages
  std::vector<Vec3> points;
};

// Files larger than this are refused rather than read into memory.
inline constexpr std::uintmax_t kMaxObjBytes = 256u << 20;

// The parts of `text`, or the first problem as "<display_name>:<line>: <reason>".
// Parts without any point are dropped; a file with no part at all is an error.
Result<std::vector<ObjPart>> parse_obj(std::string_view text, const std::string& display_name);

// Reads and parses a file; refuses anything that is not a regular file.
Result<std::vector<ObjPart>> read_obj_file(const std::filesystem::path& path, const std::string& display_name);

}  // namespace oba::scene
