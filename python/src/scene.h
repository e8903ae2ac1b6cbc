// oba.Scene: a loaded scene, the starting point of any number of simulations.
//
// It keeps the JSON text it was read from (and the folder its meshes are
// found in), so that it pickles as text and a batch can send it to another
// process or machine, where it is loaded again into the same world.
#pragma once

#include <filesystem>
#include <string>

#include "oba/world/world.h"

namespace oba::python {

struct Scene {
  World world;
  std::string text;                // the scene's JSON
  std::filesystem::path base_dir;  // where relative mesh paths are resolved
  std::string display_name;        // the name messages give the scene

  // Both throw SceneError with the loader's message.
  static Scene from_text(std::string text, std::filesystem::path base_dir, std::string display_name);
  static Scene from_file(const std::filesystem::path& path);
};

}  // namespace oba::python
