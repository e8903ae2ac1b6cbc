// Helpers shared by the scene tests: a small valid scene to break one piece
// at a time, and the loader's result as text.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "oba/scene/scene_loader.h"

namespace oba::test {

inline const std::string kDataDir = OBA_SOURCE_DIR "/tests/scene/data";

// One material, one shape, two dynamic bodies and a static floor: valid.
inline nlohmann::json minimal_scene() {
  return nlohmann::json::parse(R"({
    "frames": 10,
    "materials": [{"name": "wood", "friction": 0.3, "restitution": 0.3, "density": 800}],
    "shapes": [{"name": "cube", "type": "box", "half_extents": [0.5, 0.5, 0.5]},
               {"name": "slab", "type": "box", "half_extents": [5, 5, 0.5]}],
    "bodies": [{"name": "floor", "kind": "static", "shape": "slab", "material": "wood", "position": [0, 0, -0.5]},
               {"name": "a", "shape": "cube", "material": "wood", "position": [0, 0, 1]},
               {"name": "b", "shape": "cube", "material": "wood", "position": [0, 0, 3]}]
  })");
}

// The loader's error for `text` (named "t.json"), or "OK" when it loads.
inline std::string load_error(const std::string& text) {
  Result<World> world = load_scene_text(text, kDataDir, "t.json");
  return world.ok() ? std::string("OK") : world.error();
}

inline std::string load_error(const char* text) { return load_error(std::string(text)); }
inline std::string load_error(const nlohmann::json& scene) { return load_error(scene.dump(2)); }

}  // namespace oba::test
