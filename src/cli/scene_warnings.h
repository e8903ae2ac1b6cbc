// The scene loader's warnings on standard error, one a line, in the form of
// its errors: "<scene>:<JSON pointer>: warning: <message>".
#pragma once

#include <string>
#include <vector>

#include "oba/scene/scene_warning.h"

namespace oba::cli {

void print_scene_warnings(const std::string& scene, const std::vector<SceneWarning>& warnings);

}  // namespace oba::cli
