#include "oba/scene/shape_reader.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "oba/geometry/mass_properties.h"
#include "oba/scene/field_reader.h"
#include "oba/scene/obj_file.h"
#include "oba/scene/stl_file.h"

namespace oba::scene {
namespace {

constexpr std::string_view kTypes[] = {"box", "prism", "sphere", "hull", "obj", "stl", "compound"};
enum Type { kBox, kPrism, kSphere, kHull, kObj, kStl, kCompound };

// A hull this much larger than the faces' own volume is a part that is not
// convex: beyond the rounding of a convex mesh's written coordinates, and
// small against the mass a real hollow adds.
constexpr double kNonConvexTolerance = 1e-3;

std::string type_list() {
  std::string all;
  for (std::string_view t : kTypes) all += (all.empty() ? "" : ", ") + std::string(t);
  return all;
}

// The keys a shape (or a compound part) of `type` may have.
std::vector<std::string_view> allowed_keys(Type type, bool top_level) {
  std::vector<std::string_view> keys = {"type"};
  if (top_level) {
    keys.push_back("name");
  } else {
    keys.insert(keys.end(), {"position", "orientation"});
  }
  switch (type) {
    case kBox: keys.push_back("half_extents"); break;
    case kPrism: keys.insert(keys.end(), {"sides", "radius", "half_height"}); break;
    case kSphere: keys.push_back("radius"); break;
    case kHull: keys.push_back("points"); break;
    case kObj:
    case kStl: keys.insert(keys.end(), {"file", "scale"}); break;
    case kCompound: keys.push_back("parts"); break;
  }
  return keys;
}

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

// The parts of a mesh file: an OBJ file (`type` "obj") or an STL file ("stl").
bool read_mesh_parts(const ObjectReader& r, Type type, const Pose& pose, const std::filesystem::path& base_dir,
                     std::vector<ConvexPart>& parts) {
  Diagnostics& d = r.diagnostics();
  const std::optional<std::string> file = r.string("file");
  const double scale = r.number_or("scale", 1.0, Range::kPositive);
  if (!file) return false;
  const char* format = type == kObj ? "OBJ" : "STL";
  if (file->empty()) {
    d.error(r.pointer("file"), std::string("must name an ") + format + " file, got \"\"");
    return false;
  }
  const std::filesystem::path path = base_dir / *file;
  Result<std::vector<MeshPart>> mesh = type == kObj ? read_obj_file(path, path.string())
                                                   : read_stl_file(path, path.string());
  if (!mesh) {
    d.error(r.pointer("file"), mesh.error());
    return false;
  }
  if (mesh.value().size() > static_cast<size_t>(kMaxShapeParts)) {
    d.error(r.pointer("file"), path.string() + ": " + std::to_string(mesh.value().size()) +
                                   " parts is more than the " + std::to_string(kMaxShapeParts) +
                                   " a shape may have");
    return false;
  }
  bool ok = true;
  for (MeshPart& part : mesh.value()) {
    const std::string label = path.string() + ": part '" + part.name + "'" +
                              (part.line > 0 ? " (line " + std::to_string(part.line) + ")" : "");
    const std::string what = label + ": ";
    bool in_range = true;
    for (Vec3& p : part.points) {
      p *= scale;
      in_range = in_range && p.cwiseAbs().maxCoeff() <= kMaxLength;
    }
    if (!in_range) {
      d.error(r.pointer("scale"), what + "scaled points reach beyond ±1e6 m");
      ok = false;
      continue;
    }
    if (add_hull(part.points, pose, r.pointer("file"), what, d, parts)) {
      warn_if_not_convex(part, scale, parts.back(), r.pointer("file"), label, d);
    } else {
      ok = false;
    }
  }
  return ok;
}

// Reads one shape or compound part into `parts` (a compound adds several).
bool read_parts(const Json& value, const std::string& pointer, const std::filesystem::path& base_dir,
                bool top_level, Diagnostics& d, std::vector<ConvexPart>& parts, std::optional<std::string>* name) {
  if (!value.is_object()) {
    d.error(pointer, "must be an object, got " + describe(value));
    return false;
  }
  const auto type_it = value.find("type");
  int type = -1;
  if (type_it == value.end()) {
    d.error(pointer, "missing required key 'type' (one of " + type_list() + ")");
  } else if (!type_it->is_string()) {
    d.error(child_pointer(pointer, "type"), "must be a string, got " + describe(*type_it));
  } else {
    for (int t = 0; t < static_cast<int>(std::size(kTypes)); ++t) {
      if (kTypes[t] == type_it->get_ref<const std::string&>()) type = t;
    }
    if (type < 0) {
      d.error(child_pointer(pointer, "type"), "must be one of " + type_list() + ", got " + describe(*type_it));
    } else if (type == kCompound && !top_level) {
      d.error(child_pointer(pointer, "type"), "a compound part cannot itself be a compound");
      type = -1;
    }
  }
  if (type < 0) {
    if (name != nullptr && value.contains("name") && value["name"].is_string()) *name = value["name"].get<std::string>();
    return false;
  }

  const ObjectReader r(value, pointer, d, allowed_keys(static_cast<Type>(type), top_level));
  if (name != nullptr) *name = r.string("name");
  Pose pose;
  if (!top_level) {
    pose.position = r.vec3_or("position", Vec3::Zero(), Range::kCoordinate);
    pose.orientation = r.orientation_or("orientation", Quat::Identity());
  }
  const size_t before = d.count();
  switch (static_cast<Type>(type)) {
    case kBox: {
      const std::optional<Vec3> h = r.vec3("half_extents", Range::kLength);
      if (!h) return false;
      std::vector<Vec3> corners;
      for (int i = 0; i < 8; ++i) {
        corners.emplace_back((i & 1) ? h->x() : -h->x(), (i & 2) ? h->y() : -h->y(), (i & 4) ? h->z() : -h->z());
      }
      return add_hull(corners, pose, r.pointer("half_extents"), "", d, parts) && d.count() == before;
    }
    case kPrism: {
      const std::optional<int> sides = r.integer("sides", 3, 1000);
      const std::optional<double> radius = r.number("radius", Range::kLength);
      const std::optional<double> half_height = r.number("half_height", Range::kLength);
      if (!sides || !radius || !half_height) return false;
      std::vector<Vec3> corners;
      for (int i = 0; i < *sides; ++i) {
        const double angle = 2.0 * std::numbers::pi * i / *sides;
        corners.emplace_back(*radius * std::cos(angle), *radius * std::sin(angle), -*half_height);
        corners.emplace_back(*radius * std::cos(angle), *radius * std::sin(angle), *half_height);
      }
      return add_hull(corners, pose, r.pointer(), "", d, parts) && d.count() == before;
    }
    case kSphere: {
      const std::optional<double> radius = r.number("radius", Range::kLength);
      if (!radius) return false;
      parts.push_back(ConvexPart::make_sphere(pose.position, *radius));
      return d.count() == before;
    }
    case kHull: {
      const Json* points = r.get("points", true);
      if (points == nullptr || !check_array(*points, r.pointer("points"), d)) return false;
      std::vector<Vec3> cloud;
      for (size_t i = 0; i < points->size() && i <= static_cast<size_t>(kMaxHullPoints); ++i) {
        const std::optional<Vec3> p = read_vec3((*points)[i], child_pointer(r.pointer("points"), i),
                                                Range::kCoordinate, d);
        if (p) cloud.push_back(*p);
      }
      if (d.count() != before) return false;
      return add_hull(cloud, pose, r.pointer("points"), "", d, parts);
    }
    case kObj:
    case kStl:
      return read_mesh_parts(r, static_cast<Type>(type), pose, base_dir, parts) && d.count() == before;
    case kCompound: {
      const Json* list = r.get("parts", true);
      if (list == nullptr || !check_array(*list, r.pointer("parts"), d)) return false;
      if (list->empty()) {
        d.error(r.pointer("parts"), "a compound needs at least one part");
        return false;
      }
      if (list->size() > static_cast<size_t>(kMaxShapeParts)) {
        d.error(r.pointer("parts"), std::to_string(list->size()) + " parts is more than the " +
                                        std::to_string(kMaxShapeParts) + " a shape may have");
        return false;
      }
      bool ok = true;
      for (size_t i = 0; i < list->size(); ++i) {
        ok = read_parts((*list)[i], child_pointer(r.pointer("parts"), i), base_dir, false, d, parts, nullptr) && ok;
      }
      return ok && d.count() == before;
    }
  }
  return false;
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

}  // namespace

ShapeEntry read_shape(const Json& value, const std::string& pointer, const std::filesystem::path& base_dir,
                      Diagnostics& d) {
  ShapeEntry entry;
  std::vector<ConvexPart> parts;
  if (!read_parts(value, pointer, base_dir, true, d, parts, &entry.name)) return entry;
  if (parts.size() > static_cast<size_t>(kMaxShapeParts)) {
    d.error(pointer, std::to_string(parts.size()) + " parts is more than the " + std::to_string(kMaxShapeParts) +
                         " a shape may have");
    return entry;
  }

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
  if (intersections > kMaxPartIntersections) {
    d.error(pointer, "its parts overlap too much: the exact mass of their union would need more than " +
                         std::to_string(kMaxPartIntersections) +
                         " intersections of parts; make the parts overlap less (touching is fine)");
    return entry;
  }

  Result<Shape> shape = Shape::build(std::move(parts));
  if (!shape) {
    d.error(pointer, shape.error());
    return entry;
  }
  const double volume = shape.value().volume();
  if (!(volume > 0.0) || !std::isfinite(volume) || !std::isfinite(shape.value().diameter())) {
    d.error(pointer, "has no volume that can be computed (volume " + std::to_string(volume) + ")");
    return entry;
  }
  entry.shape = std::move(shape).value();
  return entry;
}

}  // namespace oba::scene
