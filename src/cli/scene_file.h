// A command's scene file: loaded with its warnings shown, in the form of the
// loader's errors: on standard error, one a line ("<scene>:<JSON pointer>:
// warning: <message>"), or as the "warnings" array of `--json` output.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "oba/scene/scene_warning.h"
#include "oba/util/result.h"
#include "oba/world/world.h"

namespace oba::cli {

// The world of the scene file at `path`, its warnings printed on standard
// error; or the loader's errors (the command prints them and exits
// kExitBadInput).
Result<World> load_command_scene(const std::string& path);

void print_scene_warnings(const std::string& scene, const std::vector<SceneWarning>& warnings);
// [{"pointer": ..., "message": ...}, ...]
nlohmann::ordered_json warnings_json(const std::vector<SceneWarning>& warnings);

}  // namespace oba::cli
