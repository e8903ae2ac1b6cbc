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

#include "oba/scene/scene_warning.h"
#include "oba/world/world.h"

namespace oba::python {

struct Scene {
  World world;
  std::string text;                     // the scene's JSON
  std::filesystem::path base_dir;       // where relative mesh paths are resolved (absolute)
  std::string display_name;             // the name messages give the scene
  std::vector<SceneWarning> warnings;   // the loader's, in the order found

  // Both throw SceneError with the loader's message.
  static Scene from_text(std::string text, const std::filesystem::path& base_dir, std::string display_name);
  static Scene from_file(const std::filesystem::path& path);
};

// The bodies' names, in the order of every state array.
std::vector<std::string> body_names(const World& world);

}  // namespace oba::python
