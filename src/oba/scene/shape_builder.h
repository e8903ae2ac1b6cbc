// A shape from its definition (world/definitions.h): every part checked,
// built (boxes, prisms and point lists as Qhull hulls, spheres, the parts of
// OBJ and STL files) and united into one Shape with exact mass properties.
// Both ways of describing a shape, a scene file's "shapes" entry
// (shape_reader.h) and a ShapeDef written in code (api/scene.h), are built
// here.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "oba/geometry/shape.h"
#include "oba/scene/diagnostics.h"
#include "oba/world/definitions.h"

namespace oba::scene {

// Bounds that keep a hostile scene from costing unbounded time in the
// geometry layer (its duplicate check is quadratic in the worst case, and
// inclusion–exclusion over overlapping parts is exponential).
inline constexpr int kMaxHullPoints = 20000;
inline constexpr int kMaxShapeParts = 1000;
// Polyhedra that inclusion–exclusion may have to intersect for one compound:
// a jack of three boxes needs 7.
inline constexpr int kMaxPartIntersections = 5000;

// Builds `def`, reporting each problem at `pointer` (the shape) or at the
// pointer of the part it is about, `part_pointers[i]` for def.parts[i] (one
// per part), with the field's name below it ("half_extents", "file").
// Mesh files are resolved against `base_dir`.
std::optional<Shape> build_shape(const ShapeDef& def, const std::string& pointer,
                                 std::span<const std::string> part_pointers, const std::filesystem::path& base_dir,
                                 Diagnostics& d);

}  // namespace oba::scene
