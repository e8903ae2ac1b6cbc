#include "scene_warnings.h"

#include <cstdio>

namespace oba::cli {

void print_scene_warnings(const std::string& scene, const std::vector<SceneWarning>& warnings) {
  for (const SceneWarning& w : warnings) {
    std::fprintf(stderr, "%s:%s: warning: %s\n", scene.c_str(), w.pointer.c_str(), w.message.c_str());
  }
}

nlohmann::ordered_json warnings_json(const std::vector<SceneWarning>& warnings) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const SceneWarning& w : warnings) out.push_back({{"pointer", w.pointer}, {"message", w.message}});
  return out;
}

}  // namespace oba::cli
