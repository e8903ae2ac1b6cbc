// Typed reading of one JSON object of a scene, reporting every problem with
// its pointer: wrong type, missing required key, unknown key (with the list
// of allowed ones), numbers out of their range.
//
// Each object of the format is read through one ObjectReader that is told
// up front which keys the object may have, so a misspelt key ("frction") is
// an error rather than a silently ignored default.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "oba/geometry/types.h"
#include "oba/scene/diagnostics.h"
#include "oba/scene/json_document.h"
#include "oba/scene/value_range.h"

namespace oba::scene {

// A short description of a value for messages: numbers and short strings
// verbatim, containers by their kind.
std::string describe(const Json& value);

// Reads a value that is not inside an object (an element of an array).
std::optional<double> read_number(const Json& value, std::string_view pointer, Range range, Diagnostics& d);
std::optional<int> read_int(const Json& value, std::string_view pointer, int min, int max, Diagnostics& d);
std::optional<std::string> read_string(const Json& value, std::string_view pointer, Diagnostics& d);
std::optional<Vec3> read_vec3(const Json& value, std::string_view pointer, Range range, Diagnostics& d);
// A quaternion [w, x, y, z] (normalised; zero refused) or an axis and angle
// {"axis": [x, y, z], "degrees": a} / {"axis": [x, y, z], "radians": a}.
std::optional<Quat> read_orientation(const Json& value, std::string_view pointer, Diagnostics& d);
// `true` when `value` is an array (reported otherwise).
bool check_array(const Json& value, std::string_view pointer, Diagnostics& d);

class ObjectReader {
 public:
  // Reports `value` if it is not an object, and each of its keys that is not
  // in `allowed`; every read below then returns nothing.
  ObjectReader(const Json& value, std::string pointer, Diagnostics& d, const std::vector<std::string_view>& allowed);

  bool is_object() const { return object_ != nullptr; }
  const std::string& pointer() const { return pointer_; }
  std::string pointer(std::string_view key) const { return child_pointer(pointer_, key); }
  Diagnostics& diagnostics() const { return diagnostics_; }

  bool has(std::string_view key) const;
  // The member `key`, or nullptr when absent (reported when `required`).
  const Json* get(std::string_view key, bool required = false) const;

  // Optional members: `fallback` when absent, and also when invalid (the
  // problem is reported, so no world is built from it).
  double number_or(std::string_view key, double fallback, Range range) const;
  int int_or(std::string_view key, int fallback, int min, int max) const;
  bool bool_or(std::string_view key, bool fallback) const;
  Vec3 vec3_or(std::string_view key, const Vec3& fallback, Range range) const;
  Quat orientation_or(std::string_view key, const Quat& fallback) const;

  // Required members: nothing when absent or invalid (both reported).
  std::optional<double> number(std::string_view key, Range range) const;
  std::optional<int> integer(std::string_view key, int min, int max) const;
  std::optional<std::string> string(std::string_view key) const;
  std::optional<Vec3> vec3(std::string_view key, Range range) const;
  // One of `choices`, by index.
  std::optional<int> choice(std::string_view key, std::initializer_list<std::string_view> choices,
                            bool required) const;

 private:
  const Json* object_ = nullptr;
  std::string pointer_;
  Diagnostics& diagnostics_;
};

}  // namespace oba::scene
