// The "shapes" entries of a scene: boxes, prisms, spheres, hulls of point
// lists, convex parts from OBJ files, and compounds of those, each part with
// its own pose. Every shape is built here once and shared by its bodies.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "oba/geometry/shape.h"
#include "oba/scene/diagnostics.h"
#include "oba/scene/json_document.h"

namespace oba::scene {

// Bounds that keep a hostile scene from costing unbounded time in the
// geometry layer (its duplicate check is quadratic in the worst case, and
// inclusion–exclusion over overlapping parts is exponential).
inline constexpr int kMaxHullPoints = 20000;
inline constexpr int kMaxShapeParts = 1000;
// Polyhedra that inclusion–exclusion may have to intersect for one compound:
// a jack of three boxes needs 7.
inline constexpr int kMaxPartIntersections = 5000;

struct ShapeEntry {
  std::optional<std::string> name;  // when it could be read
  std::optional<Shape> shape;       // when every part was valid
};

// Reads the shape at `pointer`; mesh files are resolved against `base_dir`.
ShapeEntry read_shape(const Json& value, const std::string& pointer, const std::filesystem::path& base_dir,
                      Diagnostics& d);

}  // namespace oba::scene
