#include "scene_file.h"

#include <cstdio>
#include <utility>

#include "oba/scene/scene_loader.h"

namespace oba::cli {

Result<oba::Scene> load_command_scene(const std::string& path) {
  Result<oba::Scene> loaded = oba::Scene::load(path);
  if (loaded.ok()) print_scene_warnings(path, loaded.value().warnings());
  return loaded;
}

Result<World> load_command_world(const std::string& path) {
  Result<LoadedScene> loaded = read_scene_file(path);
  if (!loaded.ok()) return loaded.failure();
  print_scene_warnings(path, loaded.value().warnings);
  return std::move(loaded).value().world;
}

void print_scene_warnings(const std::string& scene, const std::vector<SceneWarning>& warnings) {
  for (const SceneWarning& w : warnings) {
    // The root as the loader's errors name it, "/".
    std::fprintf(stderr, "%s:%s: warning: %s\n", scene.c_str(), w.pointer.empty() ? "/" : w.pointer.c_str(),
                 w.message.c_str());
  }
}

nlohmann::ordered_json warnings_json(const std::vector<SceneWarning>& warnings) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const SceneWarning& w : warnings) out.push_back({{"pointer", w.pointer}, {"message", w.message}});
  return out;
}

}  // namespace oba::cli
