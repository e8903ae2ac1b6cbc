// oba.Scene: a loaded scene, the starting point of any number of simulations.
//
// It keeps the JSON text it was read from (and the absolute folder its
// meshes are found in), so that it pickles as text and a batch can send it to
// another process or machine, where it is loaded again into the same world
// whatever that process's working folder.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "oba/api/scene.h"

namespace oba::python {

struct Scene {
  oba::Scene scene;                // the loaded scene of the C++ API (api/scene.h)
  std::string text;                // the scene's JSON
  std::filesystem::path base_dir;  // where relative mesh paths are resolved (absolute)
  std::string display_name;        // the name messages give the scene

  // Both throw SceneError with the loader's message.
  static Scene from_text(std::string text, const std::filesystem::path& base_dir, std::string display_name);
  static Scene from_file(const std::filesystem::path& path);
};

// The bodies' names, in the order of every state array.
template <typename SceneOrSimulation>
std::vector<std::string> body_names(const SceneOrSimulation& s) {
  std::vector<std::string> names;
  names.reserve(static_cast<size_t>(s.body_count()));
  for (int i = 0; i < s.body_count(); ++i) names.push_back(s.body_name(BodyId{i}));
  return names;
}

}  // namespace oba::python
