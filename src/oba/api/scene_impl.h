// What an oba::Scene holds: a SceneBuilder and the diagnostics of the call
// under way. Not installed: the API's own files and the in-tree Python
// package see it, a program embedding oba does not.
#pragma once

#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include "oba/api/scene.h"
#include "oba/scene/diagnostics.h"
#include "oba/scene/scene_builder.h"
#include "oba/scene/scene_loader.h"

namespace oba {

struct Scene::Impl {
  explicit Impl(std::filesystem::path dir);
  Impl(const Impl& other);
  Impl& operator=(const Impl&) = delete;

  static Impl& of(Scene& scene) { return *scene.impl_; }
  static const Impl& of(const Scene& scene) { return *scene.impl_; }
  // The scene the loader read (Scene::load, Scene::parse, and the Python
  // package, which reads the file itself to keep its text).
  static Scene from_loaded(LoadedScene loaded, const std::filesystem::path& base_dir);

  // The world a run of the scene starts from: refused when the scene has no
  // body, or when two bodies overlap at the start (SceneBuilder::finish).
  // Simulation::create runs it; so does `oba bench`, which steps a frame
  // loop of its own.
  Result<World> world_to_run() const;

  // Runs one add of the builder with diagnostics of its own: its problems
  // as the error (the builder leaves the world as it was), or its id and its
  // warnings kept.
  template <typename Add>
  auto checked(Add add) -> Result<decltype(add())> {
    diagnostics = scene::Diagnostics(builder.world().name);
    auto id = add();
    if (!diagnostics.empty()) return diagnostics.to_error();
    if constexpr (!std::is_same_v<decltype(id), Done>) {
      // Every refusal is reported; an id that names nothing without one is a bug here.
      if (!id.valid()) return Error{"refused without a reason (a bug of oba's: please report it)"};
    }
    warnings.insert(warnings.end(), diagnostics.warnings().begin(), diagnostics.warnings().end());
    return id;
  }

  std::filesystem::path base_dir;
  scene::Diagnostics diagnostics{"scene"};  // the builder reports here
  scene::SceneBuilder builder;
  std::vector<Diagnostic> warnings;
  int paths = 0;  // the paths added in code (a loaded scene's are not addressable)
};

}  // namespace oba
