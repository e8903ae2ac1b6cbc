// Convex parts from an STL file, ASCII or binary: each ASCII `solid` is one
// part, and a binary file (which holds one solid) is one part named after
// the file. The part is the convex hull of its triangles' corners.
//
// STL repeats every corner once per triangle; corners that coincide to 2e-9
// of the part's size are merged (as in OBJ files), which also lets the
// triangles of a closed surface give the volume they enclose.
//
// A file is binary when its length is exactly what the triangle count of its
// header says (84 + 50 per triangle), since binary files from many exporters
// also start with "solid"; otherwise a text file (no NUL byte) that starts
// with "solid" is ASCII, and anything else is a binary file of the wrong
// length (cut short, most likely).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "oba/scene/mesh_part.h"
#include "oba/util/result.h"

namespace oba::scene {

// The parts of the file's bytes, or the first problem as
// "<display_name>:<line>: <reason>" (ASCII) or "<display_name>: triangle <k>: <reason>" (binary).
Result<std::vector<MeshPart>> parse_stl(std::string_view bytes, const std::string& display_name);

// Reads and parses a file; refuses anything that is not a regular file of at
// most kMaxMeshBytes.
Result<std::vector<MeshPart>> read_stl_file(const std::filesystem::path& path, const std::string& display_name);

}  // namespace oba::scene
