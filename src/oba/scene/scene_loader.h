// Loading a scene file (docs/scene-format.md) into a World.
//
// The loader checks everything and never stops at the first problem: on
// failure the error lists every problem found, one per line, as
//   <file>:<JSON pointer>: <reason>     e.g. stack.json:/bodies/3/velocity/2: must be finite
//   <file>:<line>:<column>: <reason>    when the text is not JSON at all.
// No input makes it crash or hang: sizes that would cost unbounded time or
// memory (bodies, hull points, parts, nesting) are bounded and reported.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "oba/scene/diagnostics.h"
#include "oba/scene/scene_warning.h"
#include "oba/util/result.h"
#include "oba/world/world.h"

namespace oba {

// The most bodies a scene may have, generated copies included.
inline constexpr int kMaxSceneBodies = 100000;
// The largest scene file read (docs/scene-format.md): a thousand times the
// largest bundled scene; a larger one is refused before it is read, which
// would take tens of seconds for a mutated file of gigabytes.
inline constexpr std::uintmax_t kMaxSceneBytes = 64u << 20;

// A scene that loads, and the warnings about it (in the order found).
struct LoadedScene {
  World world;
  std::vector<SceneWarning> warnings;
};

// Reads the file at `path`; mesh files are resolved against its folder and
// messages name the file as `path` spells it.
Result<LoadedScene> read_scene_file(const std::filesystem::path& path);

// A scene file checked in full: the world when it is valid, otherwise every
// problem found, each located (`oba validate --json`).
struct SceneCheck {
  std::optional<World> world;
  std::vector<scene::Problem> errors;
  std::vector<SceneWarning> warnings;
  std::string message;  // the errors as load_scene_file gives them
  std::string text;     // the file's text, when it could be read
};
SceneCheck check_scene_file(const std::filesystem::path& path);

// Reads a scene from `json`; relative mesh paths are resolved against
// `base_dir`, and messages name the scene `display_name`.
Result<LoadedScene> read_scene_text(std::string_view json, const std::filesystem::path& base_dir,
                                    const std::string& display_name = "scene");

// The same, for callers that show no warnings (tests, benchmarks): the world alone.
Result<World> load_scene_file(const std::filesystem::path& path);
Result<World> load_scene_text(std::string_view json, const std::filesystem::path& base_dir,
                              const std::string& display_name = "scene");

}  // namespace oba
