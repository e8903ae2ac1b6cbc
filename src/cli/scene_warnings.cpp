#include "scene_warnings.h"

#include <cstdio>

namespace oba::cli {

void print_scene_warnings(const std::string& scene, const std::vector<SceneWarning>& warnings) {
  for (const SceneWarning& w : warnings) {
    std::fprintf(stderr, "%s:%s: warning: %s\n", scene.c_str(), w.pointer.c_str(), w.message.c_str());
  }
}

}  // namespace oba::cli
