#include "oba/api/scene.h"

#include <optional>
#include <utility>

#include "oba/api/scene_impl.h"

namespace oba {
namespace {

Result<Scene> scene_of(Result<LoadedScene> loaded, const std::filesystem::path& base_dir) {
  if (!loaded) return loaded.failure();
  return Scene::Impl::from_loaded(std::move(loaded).value(), base_dir);
}

}  // namespace

Scene Scene::Impl::from_loaded(LoadedScene loaded, const std::filesystem::path& base_dir) {
  Scene scene(base_dir);
  Impl& impl = of(scene);
  impl.warnings = std::move(loaded.warnings);
  impl.builder = scene::SceneBuilder(impl.diagnostics, base_dir, std::move(loaded.world));
  return scene;
}

Result<World> Scene::Impl::world_to_run() const {
  scene::Diagnostics d(builder.world().name);
  scene::SceneBuilder checked_builder = builder;
  checked_builder.report_to(d);
  if (checked_builder.world().bodies.empty()) d.error("/bodies", "a scene needs at least one body");
  std::optional<World> world = checked_builder.finish();
  if (!world) return d.to_error();
  return std::move(*world);
}

Scene::Impl::Impl(std::filesystem::path dir) : base_dir(std::move(dir)), builder(diagnostics, base_dir) {
  builder.world().name = "scene";
}

Scene::Impl::Impl(const Impl& other)
    : base_dir(other.base_dir),
      diagnostics(other.diagnostics),
      builder(other.builder),
      warnings(other.warnings),
      paths(other.paths) {
  builder.report_to(diagnostics);
}

Scene::Scene() : Scene(std::filesystem::path(".")) {}
Scene::Scene(const std::filesystem::path& base_dir) : impl_(std::make_unique<Impl>(base_dir)) {}
Scene::~Scene() = default;
Scene::Scene(const Scene& other)
    : impl_(other.impl_ ? std::make_unique<Impl>(*other.impl_) : std::make_unique<Impl>(".")) {}
Scene& Scene::operator=(const Scene& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
Scene::Scene(Scene&& other) noexcept = default;
Scene& Scene::operator=(Scene&& other) noexcept = default;

Result<Scene> Scene::load(const std::filesystem::path& file) {
  return scene_of(read_scene_file(file), file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path());
}

Result<Scene> Scene::parse(std::string_view json, const std::filesystem::path& base_dir, const std::string& name) {
  return scene_of(read_scene_text(json, base_dir, name), base_dir);
}

void Scene::set_name(std::string name) { impl_->builder.world().name = std::move(name); }
const std::string& Scene::name() const { return impl_->builder.world().name; }

Status Scene::set_settings(const SimulationSettings& settings) {
  return impl_->checked([&] {
    impl_->builder.set_settings(settings, "");
    return Done{};
  });
}
const SimulationSettings& Scene::settings() const { return impl_->builder.world().settings; }

Result<MaterialId> Scene::add_material(const Material& material) {
  const std::string at = scene::child_pointer("/materials", impl_->builder.world().materials.size());
  return impl_->checked([&] { return impl_->builder.add_material(material, at); });
}

Result<ShapeId> Scene::add_shape(const ShapeDef& shape) {
  const std::string at = scene::child_pointer("/shapes", impl_->builder.world().shapes.size());
  return impl_->checked([&] { return impl_->builder.add_shape(shape, at); });
}

Result<PathId> Scene::add_path(const PathDef& path) {
  const std::string at = scene::child_pointer("/paths", static_cast<size_t>(impl_->paths));
  Result<PathId> id = impl_->checked([&] { return impl_->builder.add_path(path, at); });
  if (id) ++impl_->paths;
  return id;
}

Result<BodyId> Scene::add_body(const BodyDef& body) {
  const std::string at = scene::child_pointer("/bodies", impl_->builder.world().bodies.size());
  return impl_->checked([&] { return impl_->builder.add_body(body, at); });
}

Result<JointId> Scene::add_joint(const JointDef& joint) {
  const std::string at = scene::child_pointer("/joints", impl_->builder.world().joints.size());
  return impl_->checked([&] { return impl_->builder.add_joint(joint, at); });
}

Status Scene::add_blast(const BlastEvent& blast) {
  const std::string at = scene::child_pointer("/events", impl_->builder.world().events.size());
  return impl_->checked([&] {
    impl_->builder.add_blast(blast, at);
    return Done{};
  });
}

int Scene::body_count() const { return static_cast<int>(impl_->builder.world().bodies.size()); }

std::optional<BodyId> Scene::find_body(std::string_view name) const {
  return impl_->builder.find_body(std::string(name));
}

std::string Scene::body_name(BodyId body) const {
  const std::vector<Body>& bodies = impl_->builder.world().bodies;
  if (!body.valid() || static_cast<size_t>(body.index) >= bodies.size()) return {};
  return bodies[static_cast<size_t>(body.index)].name;
}

const std::vector<Diagnostic>& Scene::warnings() const { return impl_->warnings; }

}  // namespace oba
