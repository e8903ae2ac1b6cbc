#include "oba/scene/field_reader.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "oba/geometry/rotation.h"

namespace oba::scene {
namespace {

template <typename Words>
std::string join(const Words& words) {
  std::string all;
  for (std::string_view w : words) {
    if (!all.empty()) all += ", ";
    all += w;
  }
  return all;
}

}  // namespace

std::string describe(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
      return value.dump();
    case Json::value_t::number_float:
      return format_number(value.get<double>());
    case Json::value_t::string: {
      const std::string& s = value.get_ref<const std::string&>();
      return s.size() <= 40 ? "\"" + s + "\"" : "a string of " + std::to_string(s.size()) + " characters";
    }
    case Json::value_t::array:
      return "an array of " + std::to_string(value.size());
    case Json::value_t::object:
      return "an object";
    default:
      return "binary data";
  }
}

std::optional<double> read_number(const Json& value, std::string_view pointer, Range range, Diagnostics& d) {
  if (!value.is_number()) {
    d.error(pointer, "must be a number, got " + describe(value));
    return std::nullopt;
  }
  const double v = value.get<double>();
  // The parser refuses overflowing literals; range_problem also guards
  // values built otherwise.
  const std::string problem = range_problem(v, range);
  if (!problem.empty()) {
    d.error(pointer, problem);
    return std::nullopt;
  }
  return v;
}

std::optional<int> read_int(const Json& value, std::string_view pointer, int min, int max, Diagnostics& d) {
  // Integers only: 3.0 is refused like 3.5, so a count is never rounded.
  if (value.is_number_unsigned()) {
    const auto v = value.get<Json::number_unsigned_t>();
    if (v <= static_cast<Json::number_unsigned_t>(max) && static_cast<long long>(v) >= min) {
      return static_cast<int>(v);
    }
  } else if (value.is_number_integer()) {
    const auto v = value.get<Json::number_integer_t>();
    if (v >= min && v <= max) return static_cast<int>(v);
  }
  std::string problem = "must be an integer between " + std::to_string(min) + " and " + std::to_string(max);
  const double whole = value.is_number_float() ? value.get<double>() : 0.5;
  if (std::isfinite(whole) && std::trunc(whole) == whole && std::abs(whole) < 1e15) {
    // 60.0 (or 6e1) would be described as "60", and "got 60" puzzles: say why.
    char text[32];
    std::snprintf(text, sizeof text, "%.0f", whole);
    problem += std::string(", got ") + text + ".0: the \".0\" (or an exponent) makes a JSON number a non-integer";
    if (whole >= min && whole <= max) problem += std::string("; write ") + text;
  } else {
    problem += ", got " + describe(value);
  }
  d.error(pointer, problem);
  return std::nullopt;
}

std::optional<std::string> read_string(const Json& value, std::string_view pointer, Diagnostics& d) {
  if (!value.is_string()) {
    d.error(pointer, "must be a string, got " + describe(value));
    return std::nullopt;
  }
  return value.get<std::string>();
}

bool check_array(const Json& value, std::string_view pointer, Diagnostics& d) {
  if (value.is_array()) return true;
  d.error(pointer, "must be an array, got " + describe(value));
  return false;
}

std::optional<Vec3> read_vec3(const Json& value, std::string_view pointer, Range range, Diagnostics& d) {
  if (!value.is_array() || value.size() != 3) {
    d.error(pointer, "must be an array of 3 numbers [x, y, z], got " + describe(value));
    return std::nullopt;
  }
  Vec3 v;
  bool ok = true;
  for (size_t i = 0; i < 3; ++i) {
    const std::optional<double> c = read_number(value[i], child_pointer(pointer, i), range, d);
    if (c) {
      v[static_cast<Eigen::Index>(i)] = *c;
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return v;
}

std::optional<Quat> read_orientation(const Json& value, std::string_view pointer, Diagnostics& d) {
  if (value.is_array()) {
    if (value.size() != 4) {
      d.error(pointer, "a quaternion must be an array of 4 numbers [w, x, y, z], got " + describe(value));
      return std::nullopt;
    }
    Eigen::Vector4d wxyz;
    bool ok = true;
    for (size_t i = 0; i < 4; ++i) {
      const std::optional<double> c = read_number(value[i], child_pointer(pointer, i), Range::kAny, d);
      if (c) {
        wxyz[static_cast<Eigen::Index>(i)] = *c;
      } else {
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    if (const std::string problem = zero_quaternion_problem(wxyz); !problem.empty()) {
      d.error(pointer, problem);
      return std::nullopt;
    }
    return normalised_orientation(wxyz);
  }
  if (value.is_object()) {
    ObjectReader r(value, std::string(pointer), d, {"axis", "degrees", "radians"});
    const std::optional<Vec3> axis = r.vec3("axis", Range::kAny);
    const bool degrees = r.has("degrees"), radians = r.has("radians");
    if (degrees == radians) {
      d.error(pointer, degrees ? "give the angle once: \"degrees\" or \"radians\", not both"
                               : "missing required key 'degrees' or 'radians' (the angle about the axis)");
      return std::nullopt;
    }
    const std::optional<double> angle = r.number(degrees ? "degrees" : "radians", Range::kAny);
    if (!axis || !angle) return std::nullopt;
    const double norm = axis->stableNorm();
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      d.error(r.pointer("axis"), "a rotation axis must not be zero");
      return std::nullopt;
    }
    return quat_from_axis_angle(*axis, degrees ? radians_from_degrees(*angle) : *angle);
  }
  d.error(pointer,
          "must be a quaternion [w, x, y, z] or an axis and angle {\"axis\": [x, y, z], \"degrees\": a}, got " +
              describe(value));
  return std::nullopt;
}

ObjectReader::ObjectReader(const Json& value, std::string pointer, Diagnostics& d,
                           const std::vector<std::string_view>& allowed)
    : pointer_(std::move(pointer)), diagnostics_(d) {
  if (!value.is_object()) {
    d.error(pointer_, "must be an object, got " + describe(value));
    return;
  }
  object_ = &value;
  for (const auto& [key, member] : value.items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || a == key;
    if (!known) d.error(child_pointer(pointer_, key), "unknown key '" + key + "' (allowed: " + join(allowed) + ")");
  }
}

bool ObjectReader::has(std::string_view key) const { return object_ != nullptr && object_->contains(key); }

const Json* ObjectReader::get(std::string_view key, bool required) const {
  if (object_ == nullptr) return nullptr;
  const auto it = object_->find(key);
  if (it == object_->end()) {
    if (required) diagnostics_.error(pointer_, "missing required key '" + std::string(key) + "'");
    return nullptr;
  }
  return &*it;
}

double ObjectReader::number_or(std::string_view key, double fallback, Range range) const {
  const Json* v = get(key);
  if (v == nullptr) return fallback;
  return read_number(*v, pointer(key), range, diagnostics_).value_or(fallback);
}

int ObjectReader::int_or(std::string_view key, int fallback, int min, int max) const {
  const Json* v = get(key);
  if (v == nullptr) return fallback;
  return read_int(*v, pointer(key), min, max, diagnostics_).value_or(fallback);
}

bool ObjectReader::bool_or(std::string_view key, bool fallback) const {
  const Json* v = get(key);
  if (v == nullptr) return fallback;
  if (!v->is_boolean()) {
    diagnostics_.error(pointer(key), "must be true or false, got " + describe(*v));
    return fallback;
  }
  return v->get<bool>();
}

Vec3 ObjectReader::vec3_or(std::string_view key, const Vec3& fallback, Range range) const {
  const Json* v = get(key);
  if (v == nullptr) return fallback;
  return read_vec3(*v, pointer(key), range, diagnostics_).value_or(fallback);
}

Quat ObjectReader::orientation_or(std::string_view key, const Quat& fallback) const {
  const Json* v = get(key);
  if (v == nullptr) return fallback;
  return read_orientation(*v, pointer(key), diagnostics_).value_or(fallback);
}

std::optional<double> ObjectReader::number(std::string_view key, Range range) const {
  const Json* v = get(key, true);
  if (v == nullptr) return std::nullopt;
  return read_number(*v, pointer(key), range, diagnostics_);
}

std::optional<int> ObjectReader::integer(std::string_view key, int min, int max) const {
  const Json* v = get(key, true);
  if (v == nullptr) return std::nullopt;
  return read_int(*v, pointer(key), min, max, diagnostics_);
}

std::optional<std::string> ObjectReader::string(std::string_view key) const {
  const Json* v = get(key, true);
  if (v == nullptr) return std::nullopt;
  return read_string(*v, pointer(key), diagnostics_);
}

std::optional<Vec3> ObjectReader::vec3(std::string_view key, Range range) const {
  const Json* v = get(key, true);
  if (v == nullptr) return std::nullopt;
  return read_vec3(*v, pointer(key), range, diagnostics_);
}

std::optional<int> ObjectReader::choice(std::string_view key, std::initializer_list<std::string_view> choices,
                                        bool required) const {
  const Json* v = get(key, required);
  if (v == nullptr) return std::nullopt;
  const std::optional<std::string> s = read_string(*v, pointer(key), diagnostics_);
  if (!s) return std::nullopt;
  int index = 0;
  for (std::string_view c : choices) {
    if (c == *s) return index;
    ++index;
  }
  diagnostics_.error(pointer(key), "must be one of " + join(choices) + ", got \"" + *s + "\"");
  return std::nullopt;
}

}  // namespace oba::scene
