// oba.State: the full state of a simulation at the end of a frame, the same
// as a checkpoint of `oba run` (src/oba/io/checkpoint.h): frame, time and
// each body's x, q, p, l with the accelerations the next frame starts from.
// It pickles as the checkpoint's text, whose hex floats read back to the
// same bits.
#include <pybind11/pybind11.h>

#include "arrays.h"
#include "bindings.h"
#include "oba/io/checkpoint.h"

namespace py = pybind11;

namespace oba::python {
namespace {

template <typename Get>
py::array_t<double> body_rows(const Checkpoint& c, size_t cols, Get get) {
  return make_rows(c.bodies.size(), cols, [&](size_t i, double* r) { get(c.bodies[i], r); });
}

}  // namespace

void bind_state(py::module_& m) {
  py::class_<Checkpoint>(m, "State", R"doc(
The full state of a simulation after a frame (``Simulation.state``).

Setting ``Simulation.state`` to it goes on exactly as ``oba run --resume``
from a checkpoint of that frame would: bit for bit the same frames every time
it is restored. The arrays are copies, one row per body; ``momenta`` and
``angular_momenta`` are the state of section 2.1 (velocities derive from them).
)doc")
      .def_property_readonly("frame", [](const Checkpoint& c) { return c.frame; })
      .def_property_readonly("time", [](const Checkpoint& c) { return c.time; })
      .def_property_readonly("positions",
                             [](const Checkpoint& c) {
                               return body_rows(c, 3, [](const CheckpointBody& b, double* r) { put_row(b.x, r); });
                             })
      .def_property_readonly(
          "orientations",
          [](const Checkpoint& c) {
            return body_rows(c, 4, [](const CheckpointBody& b, double* r) {
              r[0] = b.q.w(), r[1] = b.q.x(), r[2] = b.q.y(), r[3] = b.q.z();
            });
          },
          "Unit quaternions (w, x, y, z), body to world.")
      .def_property_readonly("momenta",
                             [](const Checkpoint& c) {
                               return body_rows(c, 3, [](const CheckpointBody& b, double* r) { put_row(b.p, r); });
                             })
      .def_property_readonly("angular_momenta",
                             [](const Checkpoint& c) {
                               return body_rows(c, 3, [](const CheckpointBody& b, double* r) { put_row(b.l, r); });
                             })
      .def("__repr__",
           [](const Checkpoint& c) {
             return "<oba.State frame " + std::to_string(c.frame) + ", " + std::to_string(c.bodies.size()) + " bodies>";
           })
      .def(py::pickle([](const Checkpoint& c) { return py::bytes(format_checkpoint(c)); },
                      [](const py::bytes& text) {
                        Result<Checkpoint> c = parse_checkpoint(std::string(text));
                        if (!c.ok()) throw py::value_error("oba.State: " + c.error());
                        return std::move(c).value();
                      }));
}

}  // namespace oba::python
