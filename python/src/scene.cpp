#include "scene.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <optional>

#include "bindings.h"
#include "oba/io/csv.h"
#include "oba/scene/diagnostics.h"
#include "oba/scene/scene_loader.h"

namespace py = pybind11;

namespace oba::python {
namespace {

// The JSON pointer of the first number in `value` that is not finite, or
// nothing. JSON cannot hold one, so the dict is checked before it is
// written, to report it where the loader would report any bad value.
std::optional<std::string> non_finite(const py::handle& value, const std::string& pointer) {
  if (py::isinstance<py::float_>(value)) {
    if (!std::isfinite(value.cast<double>())) return pointer;
  } else if (py::isinstance<py::dict>(value)) {
    for (auto [k, v] : value.cast<py::dict>()) {
      if (auto p = non_finite(v, scene::child_pointer(pointer, py::str(k).cast<std::string>()))) return p;
    }
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    size_t i = 0;
    for (const py::handle& v : value) {
      if (auto p = non_finite(v, scene::child_pointer(pointer, i++))) return p;
    }
  } else if (py::hasattr(value, "tolist")) {
    return non_finite(value.attr("tolist")(), pointer);
  }
  return std::nullopt;
}

// The scene dict as JSON text; NumPy arrays and scalars become lists and numbers.
std::string dict_to_json(const py::dict& scene, const std::string& name) {
  if (auto p = non_finite(scene, "")) throw SceneError(name + ":" + *p + ": must be finite");
  const py::cpp_function plain([](const py::handle& o) -> py::object {
    if (py::hasattr(o, "tolist")) return o.attr("tolist")();
    throw py::type_error("a scene holds numbers, strings, lists and dicts, not " +
                         py::str(py::type::handle_of(o).attr("__name__")).cast<std::string>());
  });
  return py::module_::import("json").attr("dumps")(scene, py::arg("default") = plain).cast<std::string>();
}

}  // namespace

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
            std::string text = dict_to_json(scene, name);
            return Scene::from_text(std::move(text), base_dir, std::move(name));
          },
          py::arg("scene"), py::arg("base_dir") = std::filesystem::path("."), py::arg("name") = "scene",
          "Loads a scene from a dict in the JSON scene format (as json.load would give it; NumPy arrays "
          "and numbers are taken as lists and numbers).")
      .def_property_readonly(
          "name", [](const Scene& s) { return s.world.name; }, "The scene's name.")
      .def_property_readonly(
          "source", [](const Scene& s) { return s.display_name; },
          "The file it was loaded from, or the name given to from_dict/from_json.")
      .def_property_readonly(
          "frames", [](const Scene& s) { return s.world.settings.frames; }, "The number of frames the scene asks for.")
      .def_property_readonly(
          "frame_time", [](const Scene& s) { return s.world.settings.frame_time; }, "Seconds per frame.")
      .def_property_readonly(
          "body_names",
          [](const Scene& s) {
            std::vector<std::string> names;
            for (const Body& b : s.world.bodies) names.push_back(b.name);
            return names;
          },
          "The bodies' names, in the order of every state array.")
      .def_property_readonly(
          "json", [](const Scene& s) { return s.text; }, "The scene's JSON text.")
      .def("__repr__",
           [](const Scene& s) {
             return "<oba.Scene '" + s.world.name + "' from " + s.display_name + ": " +
                    std::to_string(s.world.bodies.size()) + " bodies>";
           })
      .def(py::pickle([](const Scene& s) { return py::make_tuple(s.text, s.base_dir, s.display_name); },
                      [](const py::tuple& t) {
                        return Scene::from_text(t[0].cast<std::string>(), t[1].cast<std::filesystem::path>(),
                                                t[2].cast<std::string>());
                      }));
}

}  // namespace oba::python
