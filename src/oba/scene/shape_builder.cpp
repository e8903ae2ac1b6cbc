#include "oba/scene/shape_builder.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "oba/geometry/mass_properties.h"
#include "oba/scene/mesh_part.h"
#include "oba/scene/obj_file.h"
#include "oba/scene/stl_file.h"
#include "oba/scene/value_checks.h"

namespace oba::scene {
namespace {

// A hull this much larger than the faces' own volume is a part that is not
// convex: beyond the rounding of a convex mesh's written coordinates, and
// small against the mass a real hollow adds.
constexpr double kNonConvexTolerance = 1e-3;

// The hull of `points`, placed by `pose`; reports why not at `pointer`.
bool add_hull(const std::vector<Vec3>& points, const Pose& pose, const std::string& pointer,
              const std::string& what, Diagnostics& d, std::vector<ConvexPart>& parts) {
  if (points.size() > static_cast<size_t>(kMaxHullPoints)) {
    d.error(pointer, what + std::to_string(points.size()) + " points is more than the " +
                         std::to_string(kMaxHullPoints) + " a convex part may have");
    return false;
  }
  Result<ConvexPolyhedron> hull = ConvexPolyhedron::from_points(points);
  if (!hull) {
    d.error(pointer, what + "degenerate hull: " + hull.error());
    return false;
  }
  parts.push_back(ConvexPart::make_polyhedron(hull.value().transformed(pose)));
  return true;
}

std::string volume_text(double cubic_metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g m³", cubic_metres);
  return text;
}

// Warns when the hull of `part` (just added, `scale` applied) is larger than
// the volume its faces enclose: the part is not convex, and the simulation
// gives it the hull's volume and mass.
void warn_if_not_convex(const MeshPart& part, double scale, const ConvexPart& hull, const std::string& pointer,
                        const std::string& label, Diagnostics& d) {
  if (!part.enclosed_volume) return;
  const double mesh = *part.enclosed_volume * scale * scale * scale;
  const double added = polyhedron_moments(hull.polyhedron).volume - mesh;
  if (!(added > kNonConvexTolerance * mesh)) return;
  char percent[32];
  std::snprintf(percent, sizeof percent, "%.1f%%", 100.0 * added / mesh);
  d.warning(pointer, label + " is not convex: it is simulated as its convex hull, which adds " + volume_text(added) +
                         " (" + percent + ") to its " + volume_text(mesh) +
                         " and as much mass; split it into convex parts (objects or groups in an OBJ file, solids "
                         "in an STL file; docs/scene-format.md, Mesh files)");
}

// The parts of a mesh file (an OBJ or an STL file).
bool add_mesh_parts(const PartDef& def, const Pose& pose, const std::string& pointer,
                    const std::filesystem::path& base_dir, Diagnostics& d, std::vector<ConvexPart>& parts) {
  const std::string file_pointer = child_pointer(pointer, "file");
  const std::string scale_pointer = child_pointer(pointer, "scale");
  const bool stl = def.kind == PartDef::Kind::kStl;
  const bool scale_ok = ValueChecks(d, pointer).number("scale", def.scale, Range::kPositive);
  if (def.file.empty()) {
    d.error(file_pointer, std::string("must name an ") + (stl ? "STL" : "OBJ") + " file, got \"\"");
    return false;
  }
  if (!scale_ok) return false;
  const std::filesystem::path path = base_dir / def.file;
  Result<std::vector<MeshPart>> mesh = stl ? read_stl_file(path, path.string()) : read_obj_file(path, path.string());
  if (!mesh) {
    d.error(file_pointer, mesh.error());
    return false;
  }
  if (mesh.value().size() > static_cast<size_t>(kMaxShapeParts)) {
    d.error(file_pointer, path.string() + ": " + std::to_string(mesh.value().size()) + " parts is more than the " +
                              std::to_string(kMaxShapeParts) + " a shape may have");
    return false;
  }
  bool ok = true;
  for (MeshPart& part : mesh.value()) {
    const std::string label = path.string() + ": part '" + part.name + "'" +
                              (part.line > 0 ? " (line " + std::to_string(part.line) + ")" : "");
    const std::string what = label + ": ";
    bool in_range = true;
    for (Vec3& p : part.points) {
      p *= def.scale;
      in_range = in_range && p.cwiseAbs().maxCoeff() <= kMaxLength;
    }
    if (!in_range) {
      d.error(scale_pointer, what + "scaled points reach beyond ±1e6 m");
      ok = false;
      continue;
    }
    if (add_hull(part.points, pose, file_pointer, what, d, parts)) {
      warn_if_not_convex(part, def.scale, parts.back(), file_pointer, label, d);
    } else {
      ok = false;
    }
  }
  return ok;
}

// Builds one part of a shape into `parts` (a mesh file may add several).
bool add_part(const PartDef& def, const std::string& pointer, const std::filesystem::path& base_dir, Diagnostics& d,
              std::vector<ConvexPart>& parts) {
  ValueChecks c(d, pointer);
  const std::optional<Pose> pose = c.pose(def.pose);
  switch (def.kind) {
    case PartDef::Kind::kBox: {
      if (!c.vec3("half_extents", def.half_extents, Range::kLength) || !pose) return false;
      const Vec3& h = def.half_extents;
      std::vector<Vec3> corners;
      for (int i = 0; i < 8; ++i) {
        corners.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
      }
      return add_hull(corners, *pose, c.pointer("half_extents"), "", d, parts);
    }
    case PartDef::Kind::kPrism: {
      c.integer("sides", def.sides, 3, 1000);
      c.number("radius", def.radius, Range::kLength);
      c.number("half_height", def.half_height, Range::kLength);
      if (!c.ok()) return false;
      std::vector<Vec3> corners;
      for (int i = 0; i < def.sides; ++i) {
        const double angle = 2.0 * std::numbers::pi * i / def.sides;
        corners.emplace_back(def.radius * std::cos(angle), def.radius * std::sin(angle), -def.half_height);
        corners.emplace_back(def.radius * std::cos(angle), def.radius * std::sin(angle), def.half_height);
      }
      return add_hull(corners, *pose, pointer, "", d, parts);
    }
    case PartDef::Kind::kSphere:
      if (!c.number("radius", def.radius, Range::kLength) || !pose) return false;
      parts.push_back(ConvexPart::make_sphere(pose->position, def.radius));
      return true;
    case PartDef::Kind::kHull: {
      if (def.points.size() > static_cast<size_t>(kMaxHullPoints)) {
        return c.report("points", std::to_string(def.points.size()) + " points is more than the " +
                                      std::to_string(kMaxHullPoints) + " a convex part may have");
      }
      ValueChecks points(d, c.pointer("points"));
      for (size_t i = 0; i < def.points.size(); ++i) points.vec3(std::to_string(i), def.points[i], Range::kCoordinate);
      return points.ok() && c.ok() && add_hull(def.points, *pose, c.pointer("points"), "", d, parts);
    }
    case PartDef::Kind::kObj:
    case PartDef::Kind::kStl:
      return c.ok() && add_mesh_parts(def, *pose, pointer, base_dir, d, parts);
  }
  return c.report("kind", "must be one of box, prism, sphere, hull, obj, stl");
}

// The number of polyhedra inclusion–exclusion would intersect, counted up
// to `limit` over the cliques of overlapping bounding boxes: a superset of
// the non-empty intersections Shape::build visits.
int count_intersections(const std::vector<Eigen::AlignedBox3d>& boxes, const Eigen::AlignedBox3d& current,
                        size_t next, int limit) {
  int count = 0;
  for (size_t j = next; j < boxes.size() && count <= limit; ++j) {
    const Eigen::AlignedBox3d both = current.intersection(boxes[j]);
    if (both.isEmpty()) continue;
    count += 1 + count_intersections(boxes, both, j + 1, limit - count);
  }
  return count;
}

// Whether the exact mass of the union of `parts` can be had at a bounded cost.
bool few_enough_intersections(const std::vector<ConvexPart>& parts) {
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const ConvexPart& part : parts) {
    if (part.is_sphere()) continue;
    Eigen::AlignedBox3d box;
    for (const Vec3& v : part.polyhedron.vertices()) box.extend(v);
    boxes.push_back(box);
  }
  int intersections = 0;
  for (size_t i = 0; i < boxes.size() && intersections <= kMaxPartIntersections; ++i) {
    intersections += count_intersections(boxes, boxes[i], i + 1, kMaxPartIntersections - intersections);
  }
  return intersections <= kMaxPartIntersections;
}

}  // namespace

std::optional<Shape> build_shape(const ShapeDef& def, const std::string& pointer,
                                 std::span<const std::string> part_pointers, const std::filesystem::path& base_dir,
                                 Diagnostics& d) {
  if (def.parts.empty()) {
    d.error(pointer, "a shape needs at least one part");
    return std::nullopt;
  }
  if (def.parts.size() > static_cast<size_t>(kMaxShapeParts)) {
    d.error(pointer, std::to_string(def.parts.size()) + " parts is more than the " + std::to_string(kMaxShapeParts) +
                         " a shape may have");
    return std::nullopt;
  }
  std::vector<ConvexPart> parts;
  bool ok = true;
  for (size_t i = 0; i < def.parts.size(); ++i) {
    // A shape of one part is written in a file as that part: its problems are the shape's.
    const std::string at = i < part_pointers.size() ? part_pointers[i]
                           : def.parts.size() == 1 ? pointer
                                                   : child_pointer(child_pointer(pointer, "parts"), i);
    ok = add_part(def.parts[i], at, base_dir, d, parts) && ok;
  }
  if (!ok) return std::nullopt;
  if (parts.size() > static_cast<size_t>(kMaxShapeParts)) {
    d.error(pointer, std::to_string(parts.size()) + " parts is more than the " + std::to_string(kMaxShapeParts) +
                         " a shape may have");
    return std::nullopt;
  }
  if (!few_enough_intersections(parts)) {
    d.error(pointer, "its parts overlap too much: the exact mass of their union would need more than " +
                         std::to_string(kMaxPartIntersections) +
                         " intersections of parts; make the parts overlap less (touching is fine)");
    return std::nullopt;
  }
  Result<Shape> shape = Shape::build(std::move(parts));
  if (!shape) {
    d.error(pointer, shape.error());
    return std::nullopt;
  }
  const double volume = shape.value().volume();
  if (!(volume > 0.0) || !std::isfinite(volume) || !std::isfinite(shape.value().diameter())) {
    d.error(pointer, "has no volume that can be computed (volume " + std::to_string(volume) + ")");
    return std::nullopt;
  }
  return std::move(shape).value();
}

}  // namespace oba::scene
