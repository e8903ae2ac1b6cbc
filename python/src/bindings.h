// The pieces of the _oba extension module (python/oba/ wraps it): each file
// binds one concept, module.cpp puts them together.
#pragma once

#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>

namespace oba::python {

// A scene the loader refused; oba.SceneError (a ValueError) in Python, its
// message the loader's, one problem per line with its JSON pointer.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An output file that could not be written; oba.OutputError (an OSError).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void bind_scene(pybind11::module_& m);
void bind_state(pybind11::module_& m);
void bind_simulation(pybind11::module_& m);

}  // namespace oba::python
