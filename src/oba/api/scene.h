// oba::Scene: what to simulate, built in code or loaded from a scene file
// (public API, docs/library.md).
//
//   oba::Scene scene;
//   const oba::MaterialId wood = scene.add_material({.name = "wood"}).value();
//   const oba::ShapeId cube = scene.add_shape(oba::ShapeDef::box({0.05, 0.05, 0.05})).value();
//   oba::BodyDef body{.name = "cube", .shape = cube, .material = wood};
//   body.pose.position = {0, 0, 1};
//   oba::Result<oba::BodyId> id = scene.add_body(body);
//
// Each add checks its definition and, refused, returns an Error whose
// diagnostics are placed where a scene file would have the value
// ("/bodies/2/velocity/0: must be finite, got nan"); the scene is then as it
// was before the call. A scene is a value: copies are independent, and each
// Simulation starts from its own. A moved-from scene may only be assigned
// to, copied (as an empty scene) or destroyed.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "oba/util/result.h"
#include "oba/world/definitions.h"
#include "oba/world/material.h"
#include "oba/world/scripted_event.h"
#include "oba/world/settings.h"

namespace oba {

class Scene {
 public:
  // An empty scene with the default settings (world/settings.h), named
  // "scene". Relative mesh files are found from the current folder.
  Scene();
  // An empty scene whose relative mesh files are found in `base_dir`.
  explicit Scene(const std::filesystem::path& base_dir);
  ~Scene();
  Scene(const Scene& other);
  Scene& operator=(const Scene& other);
  Scene(Scene&& other) noexcept;
  Scene& operator=(Scene&& other) noexcept;

  // A scene file (docs/scene-format.md); every problem of the file is in the
  // error at once, placed by JSON pointer, or by line and column for text
  // that is not JSON. Mesh files are found from the file's folder.
  static Result<Scene> load(const std::filesystem::path& file);
  // The same from JSON text; messages call it `name`.
  static Result<Scene> parse(std::string_view json, const std::filesystem::path& base_dir = ".",
                             const std::string& name = "scene");

  void set_name(std::string name);
  const std::string& name() const;

  // Refused (and nothing set) when a number is out of its range.
  Status set_settings(const SimulationSettings& settings);
  const SimulationSettings& settings() const;

  Result<MaterialId> add_material(const Material& material);
  // Mesh parts are read now, from the scene's folder.
  Result<ShapeId> add_shape(const ShapeDef& shape);
  Result<PathId> add_path(const PathDef& path);
  Result<BodyId> add_body(const BodyDef& body);
  Result<JointId> add_joint(const JointDef& joint);
  Status add_blast(const BlastEvent& blast);

  int body_count() const;
  std::optional<BodyId> find_body(std::string_view name) const;
  // The body's name, or "" for an id that names no body.
  std::string body_name(BodyId body) const;

  // What the loader and the builder warned of (a mesh part that is not
  // convex, simulated as its larger hull), in the order found.
  const std::vector<Diagnostic>& warnings() const;

  struct Impl;  // api/scene_impl.h, not installed

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace oba
