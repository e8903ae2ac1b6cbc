#include "scene.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "oba/io/csv.h"
#include "oba/scene/scene_loader.h"

namespace py = pybind11;

namespace oba::python {

Scene Scene::from_text(std::string text, std::filesystem::path base_dir, std::string display_name) {
  Result<World> world = load_scene_text(text, base_dir, display_name);
  if (!world.ok()) throw SceneError(world.error());
  return Scene{std::move(world).value(), std::move(text), std::move(base_dir), std::move(display_name)};
}

Scene Scene::from_file(const std::filesystem::path& path) {
  // The loader's own file reading, for its messages (no such file, ...).
  Result<World> world = load_scene_file(path);
  if (!world.ok()) throw SceneError(world.error());
  Result<std::string> text = csv::read_file(path);
  if (!text.ok()) throw SceneError(path.string() + ": " + text.error());
  return Scene{std::move(world).value(), std::move(text).value(), path.parent_path(), path.string()};
}

void bind_scene(py::module_& m) {
  py::class_<Scene>(m, "Scene", R"doc(
A scene loaded by oba's scene loader (docs/scene-format.md).

Build one with ``Scene.load(path)``, ``Scene.from_dict(d)`` or
``Scene.from_json(text)``; a scene that the loader refuses raises
``oba.SceneError`` with every problem, one per line, each with its JSON
pointer (``scene:/bodies/3/velocity/2: must be finite``). A scene is
immutable: each ``Simulation`` starts from its own copy. Scenes pickle (as
their JSON text), so they can be sent to batch workers.
)doc")
      .def_static("load", &Scene::from_file, py::arg("path"),
                  "Loads a scene file; relative mesh paths are resolved against its folder.")
      .def_static(
          "from_json",
          [](std::string text, const std::filesystem::path& base_dir, std::string name) {
            return Scene::from_text(std::move(text), base_dir, std::move(name));
          },
          py::arg("text"), py::arg("base_dir") = std::filesystem::path("."), py::arg("name") = "scene",
          "Loads a scene from its JSON text; messages call it `name`, meshes are found in `base_dir`.")
      .def_static(
          "from_dict",
          [](const py::dict& scene, const std::filesystem::path& base_dir, std::string name) {
            // allow_nan=False: a NaN is refused here with Python's message
            // rather than written as the non-JSON token NaN.
            std::string text = py::module_::import("json").attr("dumps")(scene, py::arg("allow_nan") = false).cast<std::string>();
            return Scene::from_text(std::move(text), base_dir, std::move(name));
          },
          py::arg("scene"), py::arg("base_dir") = std::filesystem::path("."), py::arg("name") = "scene",
          "Loads a scene from a dict in the JSON scene format (as json.load would give it).")
      .def_property_readonly("name", [](const Scene& s) { return s.world.name; }, "The scene's name.")
      .def_property_readonly("source", [](const Scene& s) { return s.display_name; },
                             "The file it was loaded from, or the name given to from_dict/from_json.")
      .def_property_readonly("frames", [](const Scene& s) { return s.world.settings.frames; },
                             "The number of frames the scene asks for.")
      .def_property_readonly("frame_time", [](const Scene& s) { return s.world.settings.frame_time; },
                             "Seconds per frame.")
      .def_property_readonly(
          "body_names",
          [](const Scene& s) {
            std::vector<std::string> names;
            for (const Body& b : s.world.bodies) names.push_back(b.name);
            return names;
          },
          "The bodies' names, in the order of every state array.")
      .def_property_readonly("json", [](const Scene& s) { return s.text; }, "The scene's JSON text.")
      .def("__repr__",
           [](const Scene& s) {
             return "<oba.Scene '" + s.world.name + "' from " + s.display_name + ": " +
                    std::to_string(s.world.bodies.size()) + " bodies>";
           })
      .def(py::pickle(
          [](const Scene& s) { return py::make_tuple(s.text, s.base_dir, s.display_name); },
          [](const py::tuple& t) {
            return Scene::from_text(t[0].cast<std::string>(), t[1].cast<std::filesystem::path>(),
                                    t[2].cast<std::string>());
          }));
}

}  // namespace oba::python
