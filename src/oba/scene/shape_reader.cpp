#include "oba/scene/shape_reader.h"

#include <vector>

#include "oba/scene/field_reader.h"
#include "oba/scene/shape_builder.h"

namespace oba::scene {
namespace {

constexpr std::string_view kTypes[] = {"box", "prism", "sphere", "hull", "obj", "stl", "compound"};
enum Type { kBox, kPrism, kSphere, kHull, kObj, kStl, kCompound };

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

// The definition of a shape being read, each part with its pointer.
struct ShapeReading {
  ShapeDef def;
  std::vector<std::string> part_pointers;
};

// Reads one shape or compound part into `reading` (a compound adds one part
// for each of its own); false when a problem was reported.
bool read_parts(const Json& value, const std::string& pointer, bool top_level, Diagnostics& d, ShapeReading& reading,
                std::optional<std::string>* name) {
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
  PartDef part;
  if (!top_level) {
    part.pose.position = r.vec3_or("position", Vec3::Zero(), Range::kCoordinate);
    part.pose.orientation = r.orientation_or("orientation", Quat::Identity());
  }
  switch (static_cast<Type>(type)) {
    case kBox: {
      const std::optional<Vec3> h = r.vec3("half_extents", Range::kLength);
      if (!h) return false;
      part = PartDef::box(*h, part.pose);
      break;
    }
    case kPrism: {
      const std::optional<int> sides = r.integer("sides", 3, 1000);
      const std::optional<double> radius = r.number("radius", Range::kLength);
      const std::optional<double> half_height = r.number("half_height", Range::kLength);
      if (!sides || !radius || !half_height) return false;
      part = PartDef::prism(*sides, *radius, *half_height, part.pose);
      break;
    }
    case kSphere: {
      const std::optional<double> radius = r.number("radius", Range::kLength);
      if (!radius) return false;
      part = PartDef::sphere(*radius, part.pose);
      break;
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
      part = PartDef::hull(std::move(cloud), part.pose);
      break;
    }
    case kObj:
    case kStl: {
      const std::optional<std::string> file = r.string("file");
      const double scale = r.number_or("scale", 1.0, Range::kPositive);
      if (!file) return false;
      part.kind = type == kObj ? PartDef::Kind::kObj : PartDef::Kind::kStl;
      part.file = *file;
      part.scale = scale;
      break;
    }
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
        ok = read_parts((*list)[i], child_pointer(r.pointer("parts"), i), false, d, reading, nullptr) && ok;
      }
      return ok;
    }
  }
  reading.def.parts.push_back(std::move(part));
  reading.part_pointers.push_back(pointer);
  return true;
}

}  // namespace

ShapeEntry read_shape(const Json& value, const std::string& pointer, Diagnostics& d) {
  ShapeEntry entry;
  ShapeReading reading;
  const size_t before = d.count();
  if (!read_parts(value, pointer, true, d, reading, &entry.name) || d.count() != before) return entry;
  entry.def = std::move(reading.def);
  entry.part_pointers = std::move(reading.part_pointers);
  return entry;
}

}  // namespace oba::scene
