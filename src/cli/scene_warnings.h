// The scene loader's warnings, as the commands show them: on standard error,
// one a line, in the form of its errors ("<scene>:<JSON pointer>: warning:
// <message>"), or as the "warnings" array of `--json` output.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "oba/scene/scene_warning.h"

namespace oba::cli {

void print_scene_warnings(const std::string& scene, const std::vector<SceneWarning>& warnings);
// [{"pointer": ..., "message": ...}, ...]
nlohmann::ordered_json warnings_json(const std::vector<SceneWarning>& warnings);

}  // namespace oba::cli
