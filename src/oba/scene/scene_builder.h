// A World from definitions (world/definitions.h), each checked as it is
// added. The scene file loader (scene_loader.h) and the public API's
// oba::Scene (api/scene.h) both build their worlds here, so a body placed,
// a shape built or a joint anchored in code is the same as from a file, and
// refused with the same messages.
//
// Every problem goes to the Diagnostics at the JSON pointer of what was
// added (the loader passes the entry's place in the file; the API passes
// "/bodies/<index>" and the like, as if the scene had been written out), and
// an add that fails returns an id that names nothing: the builder goes on,
// so that one pass reports every problem.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "oba/scene/diagnostics.h"
#include "oba/world/definitions.h"
#include "oba/world/world.h"

namespace oba::scene {

class SceneBuilder {
 public:
  // Mesh files are resolved against `base_dir`; `diagnostics` must outlive the builder.
  SceneBuilder(Diagnostics& diagnostics, std::filesystem::path base_dir);
  // Goes on building `world` (a loaded scene): its bodies are placed at
  // "/bodies/<index>" for messages.
  SceneBuilder(Diagnostics& diagnostics, std::filesystem::path base_dir, World world);

  // Reports from now on to `diagnostics` (a copied builder reports where its
  // copier says).
  void report_to(Diagnostics& diagnostics) { d_ = &diagnostics; }

  // The settings of the scene, checked (gravity finite, positive frame time,
  // the solver's numbers in their ranges) at `pointer` and set.
  void set_settings(const SimulationSettings& settings, const std::string& pointer);

  MaterialId add_material(const Material& material, const std::string& pointer);
  // `part_pointers`: where each part is (empty: "<pointer>/parts/<i>").
  ShapeId add_shape(const ShapeDef& shape, const std::string& pointer, std::span<const std::string> part_pointers = {});
  PathId add_path(const PathDef& path, const std::string& pointer);
  BodyId add_body(const BodyDef& body, const std::string& pointer);
  JointId add_joint(const JointDef& joint, const std::string& pointer);
  void add_blast(const BlastEvent& blast, const std::string& pointer);

  // The index of the body called `name`, when there is one.
  std::optional<BodyId> find_body(const std::string& name) const;

  // The world as built so far (bodies refused are not in it).
  const World& world() const { return world_; }
  World& world() { return world_; }

  // The world, when nothing was reported: the last check, that no two
  // bodies overlap at the start (overlap_validation.h), is made here, on a
  // world whose every entry was valid. The builder can go on after it.
  std::optional<World> finish() const;

 private:
  bool accept_material(const Material& m, const std::string& pointer);
  // Checks `def`, its orientation normalised in place.
  bool accept_body(BodyDef& def, const std::string& pointer);
  // The state of `body` from the pose of its shape's own frame (or its path).
  void place(Body& body, const BodyDef& def);

  Diagnostics* d_;  // never null
  std::filesystem::path base_dir_;
  World world_;
  std::vector<PathDef> paths_;              // as defined: poses of the shape's own frame
  std::vector<std::string> body_pointers_;  // of each body of world_
  std::map<std::string, int> body_names_;
};

}  // namespace oba::scene
