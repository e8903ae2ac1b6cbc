// The "shapes" entries of a scene: boxes, prisms, spheres, hulls of point
// lists, convex parts from OBJ files, and compounds of those, each part with
// its own pose, read into a ShapeDef and built by shape_builder.h. Every
// shape is built once and shared by its bodies.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "oba/scene/diagnostics.h"
#include "oba/scene/json_document.h"
#include "oba/scene/shape_builder.h"
#include "oba/world/definitions.h"

namespace oba::scene {

struct ShapeEntry {
  std::optional<std::string> name;  // when it could be read
  std::optional<ShapeDef> def;      // when every field was read
  std::vector<std::string> part_pointers;  // where each part of `def` is
};

// Reads the shape at `pointer` (build it with shape_builder.h or SceneBuilder).
ShapeEntry read_shape(const Json& value, const std::string& pointer, Diagnostics& d);

}  // namespace oba::scene
