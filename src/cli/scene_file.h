// A command's scene file: loaded with its warnings shown, in the form of the
// loader's errors: on standard error, one a line ("<scene>:<JSON pointer>:
// warning: <message>"), or as the "warnings" array of `--json` output.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "oba/api/scene.h"
#include "oba/scene/scene_warning.h"
#include "oba/util/result.h"
#include "oba/world/world.h"

namespace oba::cli {

// The scene file at `path` (oba::Scene of the C++ API), its warnings printed
// on standard error; or the loader's errors (the command prints them and
// exits kExitBadInput).
Result<oba::Scene> load_command_scene(const std::string& path);
// The same as a World, for the commands that look inside the frame loop
// (bench, contacts).
Result<World> load_command_world(const std::string& path);

void print_scene_warnings(const std::string& scene, const std::vector<SceneWarning>& warnings);
// [{"pointer": ..., "message": ...}, ...]
nlohmann::ordered_json warnings_json(const std::vector<SceneWarning>& warnings);

}  // namespace oba::cli
