// oba.Simulation: the C++ API's oba::Simulation (api/simulation.h) stepped
// from Python, its state read and written as NumPy arrays and checked by the
// API, its outputs written by the API's recording, which is `oba run`'s, so
// that the files are the command's bytes.
//
// Writes to the state restart the frame loop on the new state, as a
// simulation started from it would (accelerations from its contacts, no warm
// start), so what follows a write depends on the state alone. Writing a full
// State goes on as `oba run --resume` from that checkpoint.
#include "oba/api/simulation_impl.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "oba/io/checkpoint.h"
#include "scene.h"

namespace py = pybind11;

namespace oba::python {
namespace {

using StatsRow = std::array<double, FrameStats::kColumns.size()>;

py::str column_name(size_t c) { return py::str(FrameStats::kColumns[c].data(), FrameStats::kColumns[c].size()); }

py::dict stats_dict(const StatsRow& row) {
  py::dict d;
  for (size_t c = 0; c < row.size(); ++c) d[column_name(c)] = row[c];
  return d;
}

// The frame column of a statistics row.
int frame_of(const StatsRow& row) { return static_cast<int>(row[0]); }
static_assert(FrameStats::kColumns[0] == "frame");

// The error of an API call as Python's: ValueError, the message after `what`.
void check(const Status& status, const std::string& what) {
  if (!status.ok()) throw py::value_error(what + ": " + status.error());
}

class PySimulation {
 public:
  PySimulation(const Scene& scene, std::optional<std::filesystem::path> out, bool contacts)
      : sim_(created(scene)), settings_(scene.scene.settings()) {
    if (out) {
      if (Status r = sim_.record(*out, contacts); !r.ok()) throw OutputError(r.error());
      out_ = *out;
      files_ = sim_.recorded_files();
    }
  }
  PySimulation(const PySimulation&) = delete;
  PySimulation& operator=(const PySimulation&) = delete;

  // Steps n frames with the GIL released; between frames it takes the GIL
  // back to let Python handle signals, so Ctrl-C raises KeyboardInterrupt
  // after a whole frame, its outputs written.
  py::object step(int n) {
    if (n < 0) throw py::value_error("step: the number of frames must be >= 0");
    Busy busy(*this);
    for (int i = 0; i < n; ++i) {
      {
        py::gil_scoped_release release;
        frame();
      }
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    return last_stats();
  }

  py::object stats() const {
    check_idle();
    return last_stats();
  }

  // The statistics of the frame the simulation is at, when it stepped to it.
  py::object last_stats() const {
    if (history_.empty() || frame_of(history_.back()) != sim_.frame()) return py::none();
    return stats_dict(history_.back());
  }

  py::dict stats_history() const {
    check_idle();
    py::dict d;
    for (size_t c = 0; c < FrameStats::kColumns.size(); ++c) {
      py::array_t<double> col(static_cast<py::ssize_t>(history_.size()));
      auto v = col.mutable_unchecked<1>();
      for (size_t f = 0; f < history_.size(); ++f) v(static_cast<py::ssize_t>(f)) = history_[f][c];
      d[column_name(c)] = col;
    }
    return d;
  }

  py::dict contacts() const {
    check_idle();
    const std::vector<ContactPoint> cs = sim_.contacts();
    py::array_t<int> bodies({cs.size(), size_t{2}});
    auto b = bodies.mutable_unchecked<2>();
    for (size_t i = 0; i < cs.size(); ++i) {
      b(static_cast<py::ssize_t>(i), 0) = cs[i].a.index;
      b(static_cast<py::ssize_t>(i), 1) = cs[i].b.index;
    }
    py::dict d;
    d["points"] = make_rows(cs.size(), 3, [&](size_t i, double* r) { put_row(cs[i].point, r); });
    d["normals"] = make_rows(cs.size(), 3, [&](size_t i, double* r) { put_row(cs[i].normal, r); });
    d["bodies"] = bodies;
    return d;
  }

  py::array_t<double> positions() const {
    return body_rows(3, [](const BodyState& b, double* r) { put_row(b.position, r); });
  }
  py::array_t<double> orientations() const {
    return body_rows(4, [](const BodyState& b, double* r) {
      r[0] = b.orientation.w(), r[1] = b.orientation.x(), r[2] = b.orientation.y(), r[3] = b.orientation.z();
    });
  }
  py::array_t<double> velocities() const {
    return body_rows(3, [](const BodyState& b, double* r) { put_row(b.velocity, r); });
  }
  py::array_t<double> angular_velocities() const {
    return body_rows(3, [](const BodyState& b, double* r) { put_row(b.angular_velocity, r); });
  }

  void set_positions(const py::handle& a) {
    write_rows(a, 3, "positions", [](BodyState& b, const double* r) { b.position = row_vec3(r); });
  }
  void set_orientations(const py::handle& a) {
    write_rows(a, 4, "orientations", [](BodyState& b, const double* r) { b.orientation = Quat(r[0], r[1], r[2], r[3]); });
  }
  void set_velocities(const py::handle& a) {
    write_rows(a, 3, "velocities", [](BodyState& b, const double* r) { b.velocity = row_vec3(r); });
  }
  void set_angular_velocities(const py::handle& a) {
    write_rows(a, 3, "angular_velocities", [](BodyState& b, const double* r) { b.angular_velocity = row_vec3(r); });
  }

  // The state, as the API's checkpoint: taking it drops the warm starts
  // between frames, so that this run and every run set to the state go on
  // alike (api/simulation.h).
  Checkpoint state() {
    check_idle();
    return Simulation::Impl::of(sim_).take_checkpoint();
  }

  void set_state(const Checkpoint& c) {
    Busy busy(*this);
    check(Simulation::Impl::of(sim_).restore(c), "state");
    // The frames after the state's are no longer this run's.
    while (!history_.empty() && frame_of(history_.back()) > c.frame) history_.pop_back();
  }

  void reset() {
    Busy busy(*this);
    check(sim_.reset(), "reset");
    history_.clear();
  }

  int body_index(const std::string& name) const {
    if (const std::optional<BodyId> id = sim_.find_body(name)) return id->index;
    throw py::key_error("no body named '" + name + "'");
  }
  std::vector<std::string> body_names() const { return python::body_names(sim_); }
  std::vector<std::string> body_kinds() const {
    std::vector<std::string> kinds;
    for (int i = 0; i < sim_.body_count(); ++i) kinds.emplace_back(to_string(sim_.body_kind(BodyId{i}).value()));
    return kinds;
  }
  py::array_t<double> masses() const {
    py::array_t<double> m(sim_.body_count());
    auto v = m.mutable_unchecked<1>();
    for (int i = 0; i < sim_.body_count(); ++i) v(i) = sim_.mass(BodyId{i}).value();
    return m;
  }

  std::uint64_t state_hash() const {
    check_idle();
    return sim_.state_hash();
  }
  int frame_count() const { return sim_.frame(); }
  double time() const { return sim_.time(); }
  const SimulationSettings& settings() const { return settings_; }

  py::object out() const {
    if (!out_) return py::none();
    return py::cast(*out_);
  }
  py::dict files() const {
    py::dict d;
    for (const std::filesystem::path& f : files_) d[py::str(f.filename().string())] = py::cast(f);
    return d;
  }
  void write_glb() const {
    check_idle();  // the frame under way adds to the animation
    if (!out_) throw py::value_error("write_glb: the simulation has no output folder (Simulation(scene, out=...))");
    if (closed_) return;  // close() wrote it
    if (Status r = sim_.write_animation(); !r.ok()) throw OutputError(r.error());
  }
  py::dict close() {
    check_idle();  // the frame under way reads closed_ without the GIL
    if (out_ && !closed_) {
      if (Status r = sim_.stop_recording(); !r.ok()) throw OutputError(r.error());
      closed_ = true;
    }
    return files();
  }

 private:
  static Simulation created(const Scene& scene) {
    Result<Simulation> sim = Simulation::create(scene.scene);
    if (!sim.ok()) throw SceneError(sim.error());
    return std::move(sim).value();
  }

  // Refuses calls from another thread while step() runs without the GIL:
  // the frame changes what they would read or write.
  void check_idle() const {
    if (busy_) throw py::value_error("the simulation is stepping in another thread");
  }
  struct Busy {
    explicit Busy(PySimulation& s) : sim(s) {
      sim.check_idle();
      sim.busy_ = true;
    }
    ~Busy() { sim.busy_ = false; }
    PySimulation& sim;
  };

  template <typename Get>
  py::array_t<double> body_rows(size_t cols, Get get) const {
    check_idle();
    const std::vector<BodyState> states = sim_.bodies();
    return make_rows(states.size(), cols, [&](size_t i, double* r) { get(states[i], r); });
  }

  void frame() {
    if (closed_) throw OutputError("the simulation was closed: its outputs are complete");
    Result<FrameStats> s = sim_.step(1);
    if (!s.ok()) throw OutputError(s.error());
    history_.push_back(s.value().values());
  }

  // Writes one row per body from `a` into the bodies' states, checked by the
  // API (api/simulation.h: static and animated bodies keep their values,
  // orientations unit, no overlap; refused, nothing changes).
  template <typename Set>
  void write_rows(const py::handle& a, size_t cols, const std::string& what, Set set) {
    Busy busy(*this);
    std::vector<BodyState> states = sim_.bodies();
    auto arr = checked_rows(a, states.size(), cols, what);
    const double* d = arr.data();
    for (size_t i = 0; i < states.size(); ++i) set(states[i], d + i * cols);
    check(sim_.set_bodies(states), what);
  }

  Simulation sim_;
  SimulationSettings settings_;
  std::optional<std::filesystem::path> out_;
  std::vector<std::filesystem::path> files_;
  std::vector<StatsRow> history_;
  bool closed_ = false;
  bool busy_ = false;
};

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<PySimulation>(m, "Simulation", R"doc(
One run of a scene: ``step()`` advances it a frame at a time, the state is
read and written as NumPy arrays (one row per body, in ``body_names`` order,
scene axes: z up, SI units).

``Simulation(scene, out=DIR, contacts=False)`` also writes the outputs of
``oba run`` into DIR (animation.glb, trajectory.csv, stats.csv and, with
``contacts``, contacts.csv) from the same code, so a run gives the command's
bytes; the trajectory and statistics are written as frames finish, the .glb
by ``close()`` (or ``with``, or when the simulation is dropped).

Writing positions, orientations, velocities or angular velocities changes the
dynamic bodies (static and animated ones must keep their values), is refused
with a ValueError when it makes two bodies overlap, and restarts the frame
loop from the new state as a fresh simulation of it would.
)doc")
      .def(py::init<const Scene&, std::optional<std::filesystem::path>, bool>(), py::arg("scene"),
           py::arg("out") = py::none(), py::arg("contacts") = false)
      .def("step", &PySimulation::step, py::arg("n") = 1, R"doc(
Advances n frames and returns the last one's statistics (None when n is 0).
The GIL is released while frames run. Ctrl-C raises KeyboardInterrupt after
the frame under way: the state and the outputs are those of a whole frame
and the simulation steps on.
)doc")
      .def_property_readonly("stats", &PySimulation::stats,
                             "The statistics of the current frame as a dict (the columns of stats.csv), or None "
                             "when it was not stepped to (a new simulation, or after reset() or a state set).")
      .def_property_readonly("stats_history", &PySimulation::stats_history,
                             "Every frame stepped so far up to the current one: a dict of column name to a "
                             "float64 array; reset() and setting state drop the rows of the frames after the new one.")
      .def_property_readonly("contacts", &PySimulation::contacts, R"doc(
The contact points of the last frame at its final positions: a dict of
``points`` (k, 3), ``normals`` (k, 3, unit, from the first body to the
second) and ``bodies`` (k, 2, body indices).
)doc")
      .def_property("positions", &PySimulation::positions, &PySimulation::set_positions, "(n, 3) centres of mass, m.")
      .def_property("orientations", &PySimulation::orientations, &PySimulation::set_orientations,
                    "(n, 4) unit quaternions (w, x, y, z), body to world; written ones must be unit within 1e-6.")
      .def_property("velocities", &PySimulation::velocities, &PySimulation::set_velocities,
                    "(n, 3) velocities of the centres of mass, m/s (written as momenta p = m v).")
      .def_property("angular_velocities", &PySimulation::angular_velocities, &PySimulation::set_angular_velocities,
                    "(n, 3) angular velocities in world axes, rad/s (written as angular momenta l = I ω).")
      .def_property("state", &PySimulation::state, &PySimulation::set_state,
                    "The full state (oba.State); setting it goes on as `oba run --resume` from it. Reading it "
                    "drops the warm starts between frames, as a checkpoint of `oba run` does, so that this run "
                    "and every run set to it go on bit for bit alike. With an output folder, only a state of the "
                    "current frame can be set (ValueError otherwise): the files hold every frame once, in order.")
      .def("reset", &PySimulation::reset,
           "Goes back to the scene's start: the same frames follow, bit for bit (and stats_history starts again). "
           "With an output folder, only at frame 0.")
      .def_property_readonly("body_names", &PySimulation::body_names)
      .def_property_readonly("body_kinds", &PySimulation::body_kinds,
                             "'dynamic', 'static' or 'animated' for each body.")
      .def_property_readonly("masses", &PySimulation::masses, "(n,) masses, kg (0 for static and animated bodies).")
      .def(
          "state_hash", &PySimulation::state_hash,
          "The state hash of the current state: stats.csv's state_hash after a frame, `oba run --hash` after the "
          "last (docs/outputs.md#the-state-hash).")
      .def("body_index", &PySimulation::body_index, py::arg("name"), "The index of the body called `name` (KeyError).")
      .def_property_readonly(
          "frame", &PySimulation::frame_count, "Frames completed.")
      .def_property_readonly(
          "time", &PySimulation::time, "Simulated seconds.")
      .def_property_readonly(
          "scene_frames", [](const PySimulation& s) { return s.settings().frames; },
          "The number of frames the scene asks for.")
      .def_property_readonly("frame_time", [](const PySimulation& s) { return s.settings().frame_time; })
      .def_property_readonly("out", &PySimulation::out, "The output folder, or None.")
      .def_property_readonly("files", &PySimulation::files, "The output files: a dict of file name to path.")
      .def("write_glb", &PySimulation::write_glb, "Writes animation.glb with every frame so far (atomically).")
      .def("close", &PySimulation::close,
           "Writes animation.glb and ends the outputs; returns files. Stepping on is an OutputError.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](PySimulation& s, const py::args&) { s.close(); });
}

}  // namespace oba::python
