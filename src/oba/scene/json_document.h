// Parsing the text of a scene into a JSON value, with every syntax problem
// located by line and column.
//
// nlohmann::json's own parser is driven through its SAX interface rather than
// json::parse, for three reasons: parse_error then carries the byte position
// for every failure (json::parse throws a position-less out_of_range for a
// number that overflows, such as 1e400); a key repeated in one object is
// reported instead of silently keeping the last value; and nesting deeper
// than any scene needs is refused before it costs memory.
#pragma once

#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "oba/scene/diagnostics.h"

namespace oba::scene {

using Json = nlohmann::json;

// Deeper than any scene needs (the deepest scene value, a component of a
// compound part's rotation axis, sits inside seven containers);
// bounds the parser's stack.
inline constexpr int kMaxJsonDepth = 64;

// The JSON value of `text`, or nothing when it is not JSON. Repeated keys
// are reported (by their pointer) but do not stop the parse.
std::optional<Json> parse_json(std::string_view text, Diagnostics& diagnostics);

}  // namespace oba::scene
