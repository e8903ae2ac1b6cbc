// The compiled half of the oba Python package: scenes, the simulation, its
// state as NumPy arrays and its output files (docs/python.md).
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "oba/api/version.h"
#include "oba/sim/frame_stats.h"

namespace py = pybind11;

PYBIND11_MODULE(_oba, m) {
  m.doc() = "oba's C++ core: scenes, simulations, state and outputs (see the oba package)";
  // The library's version, "MAJOR.MINOR.PATCH" (oba --version's).
  m.attr("__version__") = oba::version();
  py::register_exception<oba::python::SceneError>(m, "SceneError", PyExc_ValueError);
  py::register_exception<oba::python::OutputError>(m, "OutputError", PyExc_OSError);
  py::list columns;
  for (std::string_view c : oba::FrameStats::kColumns) columns.append(py::str(c.data(), c.size()));
  m.attr("STATS_COLUMNS") = py::tuple(columns);
  oba::python::bind_scene(m);
  oba::python::bind_state(m);
  oba::python::bind_simulation(m);
}
