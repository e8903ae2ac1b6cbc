#include "scene.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <optional>
#include <set>

#include "bindings.h"
#include "oba/scene/diagnostics.h"
#include "oba/api/scene_impl.h"
#include "oba/scene/scene_loader.h"

namespace py = pybind11;

namespace oba::python {
namespace {

// `value` with each number that is not finite replaced by None, its JSON
// pointer kept in `found`: JSON cannot hold one, so the loader is given a
// null there and its "got null" is reported as what it is.
py::object without_non_finite(const py::handle& value, const std::string& pointer, std::set<std::string>& found) {
  if (py::isinstance<py::float_>(value)) {
    if (std::isfinite(value.cast<double>())) return py::reinterpret_borrow<py::object>(value);
    found.insert(pointer);
    return py::none();
  }
  if (py::isinstance<py::dict>(value)) {
    py::dict copy;
    for (auto [k, v] : value.cast<py::dict>()) {
      copy[k] = without_non_finite(v, scene::child_pointer(pointer, py::str(k).cast<std::string>()), found);
    }
    return copy;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    py::list copy;
    size_t i = 0;
    for (const py::handle& v : value) copy.append(without_non_finite(v, scene::child_pointer(pointer, i++), found));
    return copy;
  }
  if (py::hasattr(value, "tolist")) return without_non_finite(value.attr("tolist")(), pointer, found);
  return py::reinterpret_borrow<py::object>(value);
}

// The scene dict as JSON text; NumPy arrays and scalars become lists and
// numbers, numbers that are not finite null (their pointers in `found`).
std::string dict_to_json(const py::dict& scene, std::set<std::string>& found) {
  const py::object plain_scene = without_non_finite(scene, "", found);
  const py::cpp_function plain([](const py::handle& o) -> py::object {
    if (py::hasattr(o, "tolist")) return o.attr("tolist")();
    throw py::type_error("a scene holds numbers, strings, lists and dicts, not " +
                         py::str(py::type::handle_of(o).attr("__name__")).cast<std::string>());
  });
  return py::module_::import("json").attr("dumps")(plain_scene, py::arg("default") = plain).cast<std::string>();
}

// Every problem of a scene whose numbers at `found` were not finite: the
// loader's, with its "got null" at those places said as "must be finite".
std::string non_finite_message(const Error& error, const std::set<std::string>& found, const std::string& name) {
  std::string message;
  for (const Diagnostic& d : error.diagnostics) {
    const bool was_non_finite = found.contains(d.pointer) && d.message.ends_with("got null");
    if (!message.empty()) message += '\n';
    message += name + ':' + (d.pointer.empty() ? "/" : d.pointer) + ": " + (was_non_finite ? "must be finite" : d.message);
  }
  return message;
}

// oba.SceneWarning, a UserWarning; made by bind_scene and kept to the end,
// as the module is.
PyObject* scene_warning_category = nullptr;

// Issues the scene's warnings as Python warnings (oba.SceneWarning), named
// as the command names them: "stack.json:/shapes/1/file: ...".
void warn(const Scene& s) {
  for (const Diagnostic& w : s.scene.warnings()) {
    const std::string message = s.display_name + ":" + w.pointer + ": " + w.message;
    if (PyErr_WarnEx(scene_warning_category, message.c_str(), 1) != 0) throw py::error_already_set();
  }
}

}  // namespace

Scene Scene::from_text(std::string text, const std::filesystem::path& base_dir, std::string display_name) {
  Result<oba::Scene> loaded = oba::Scene::parse(text, base_dir, display_name);
  if (!loaded.ok()) throw SceneError(loaded.error());
  return Scene{std::move(loaded).value(), std::move(text), std::filesystem::absolute(base_dir), std::move(display_name)};
}

Scene Scene::from_file(const std::filesystem::path& path) {
  // The loader's own reading of the file (its size limit and messages: no
  // such file, ...), which gives the text too: the file is read once.
  SceneCheck check = check_scene_file(path);
  if (!check.world) throw SceneError(check.message);
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  oba::Scene scene = oba::Scene::Impl::from_loaded(LoadedScene{std::move(*check.world), std::move(check.warnings)}, dir);
  return Scene{std::move(scene), std::move(check.text), dir, path.string()};
}

void bind_scene(py::module_& m) {
  scene_warning_category = PyErr_NewExceptionWithDoc(
      "oba.SceneWarning", "A warning of the scene loader about a scene that loads (Scene.warnings).", PyExc_UserWarning,
      nullptr);
  if (scene_warning_category == nullptr) throw py::error_already_set();
  m.attr("SceneWarning") = py::handle(scene_warning_category);
  py::class_<Scene>(m, "Scene", R"doc(
A scene loaded by oba's scene loader (docs/scene-format.md).

Build one with ``Scene.load(path)``, ``Scene.from_dict(d)`` or
``Scene.from_json(text)``; a scene that the loader refuses raises
``oba.SceneError`` with every problem, one per line, each with its JSON
pointer (``scene:/bodies/3/velocity/2: must be finite``). A scene is
immutable: each ``Simulation`` starts from its own copy. Scenes pickle (as
their JSON text and the absolute folder of their meshes), so they can be
sent to batch workers in other working folders. The loader's warnings are
kept in ``warnings`` and issued as ``oba.SceneWarning`` on loading.
)doc")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            Scene s = Scene::from_file(path);
            warn(s);
            return s;
          },
          py::arg("path"), "Loads a scene file; relative mesh paths are resolved against its folder.")
      .def_static(
          "from_json",
          [](std::string text, const std::filesystem::path& base_dir, std::string name) {
            Scene s = Scene::from_text(std::move(text), base_dir, std::move(name));
            warn(s);
            return s;
          },
          py::arg("text"), py::arg("base_dir") = std::filesystem::path("."), py::arg("name") = "scene",
          "Loads a scene from its JSON text; messages call it `name`, meshes are found in `base_dir`.")
      .def_static(
          "from_dict",
          [](const py::dict& scene, const std::filesystem::path& base_dir, std::string name) {
            std::set<std::string> non_finite;
            std::string text = dict_to_json(scene, non_finite);
            if (!non_finite.empty()) {
              // Such a dict never loads; every problem is reported at once.
              Result<LoadedScene> loaded = read_scene_text(text, base_dir, name);
              if (!loaded.ok()) throw SceneError(non_finite_message(loaded.failure(), non_finite, name));
            }
            Scene s = Scene::from_text(std::move(text), base_dir, std::move(name));
            warn(s);
            return s;
          },
          py::arg("scene"), py::arg("base_dir") = std::filesystem::path("."), py::arg("name") = "scene",
          "Loads a scene from a dict in the JSON scene format (as json.load would give it; NumPy arrays "
          "and numbers are taken as lists and numbers).")
      .def_property_readonly(
          "name", [](const Scene& s) { return s.scene.name(); }, "The scene's name.")
      .def_property_readonly(
          "source", [](const Scene& s) { return s.display_name; },
          "The file it was loaded from, or the name given to from_dict/from_json.")
      .def_property_readonly(
          "frames", [](const Scene& s) { return s.scene.settings().frames; },
          "The number of frames the scene asks for.")
      .def_property_readonly(
          "frame_time", [](const Scene& s) { return s.scene.settings().frame_time; }, "Seconds per frame.")
      .def_property_readonly(
          "body_names", [](const Scene& s) { return body_names(s.scene); },
          "The bodies' names, in the order of every state array.")
      .def_property_readonly(
          "warnings",
          [](const Scene& s) {
            py::list list;
            for (const Diagnostic& w : s.scene.warnings()) list.append(py::make_tuple(w.pointer, w.message));
            return list;
          },
          "The loader's warnings about the scene, as (JSON pointer, message) pairs; each was also issued "
          "as an oba.SceneWarning when the scene was loaded.")
      .def_property_readonly(
          "json", [](const Scene& s) { return s.text; }, "The scene's JSON text.")
      .def("__repr__",
           [](const Scene& s) {
             return "<oba.Scene '" + s.scene.name() + "' from " + s.display_name + ": " +
                    std::to_string(s.scene.body_count()) + " bodies>";
           })
      .def(py::pickle([](const Scene& s) { return py::make_tuple(s.text, s.base_dir, s.display_name); },
                      [](const py::tuple& t) {
                        return Scene::from_text(t[0].cast<std::string>(), t[1].cast<std::filesystem::path>(),
                                                t[2].cast<std::string>());
                      }));
}

}  // namespace oba::python
