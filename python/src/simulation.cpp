// oba.Simulation: one run of a scene, stepped from Python, its state read and
// written as NumPy arrays, its outputs written by the same RunOutputs as
// `oba run`'s, in the same order (outputs opened on the loaded world, then the
// simulation built on it), so that the files are the command's bytes.
//
// Writes to the state restart the frame loop on the new state, as a
// simulation started from it would (accelerations from its contacts, no warm
// start), so what follows a write depends on the state alone. Writing a full
// State goes on as `oba run --resume` from that checkpoint.
#include "oba/sim/frame_loop.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "oba/collision/close_pairs.h"
#include "oba/io/checkpoint.h"
#include "oba/io/run_outputs.h"
#include "oba/sim/frame_stats.h"
#include "oba/world/state_hash.h"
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

class PySimulation {
 public:
  PySimulation(const Scene& scene, std::optional<std::filesystem::path> out, bool contacts) : world_(scene.world) {
    if (out) {
      auto created = RunOutputs::create(*out, world_, FrameStats::kColumns, contacts);
      if (!created.ok()) throw OutputError(created.error());
      outputs_.emplace(std::move(created).value());
    }
    sim_ = std::make_unique<FrameLoop>(world_);
    initial_ = capture_checkpoint(world_);
  }
  PySimulation(const PySimulation&) = delete;
  PySimulation& operator=(const PySimulation&) = delete;

  // A simulation dropped without close() still leaves its animation.
  ~PySimulation() {
    if (outputs_ && !closed_) (void)outputs_->write_glb();
  }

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
    if (history_.empty() || frame_of(history_.back()) != world_.frame) return py::none();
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
    const std::vector<collision::Contact>& cs = sim_->contacts();
    py::array_t<int> bodies({cs.size(), size_t{2}});
    auto b = bodies.mutable_unchecked<2>();
    for (size_t i = 0; i < cs.size(); ++i) {
      b(static_cast<py::ssize_t>(i), 0) = cs[i].body_a;
      b(static_cast<py::ssize_t>(i), 1) = cs[i].body_b;
    }
    py::dict d;
    d["points"] = make_rows(cs.size(), 3, [&](size_t i, double* r) { put_row(cs[i].point, r); });
    d["normals"] = make_rows(cs.size(), 3, [&](size_t i, double* r) { put_row(cs[i].n, r); });
    d["bodies"] = bodies;
    return d;
  }

  py::array_t<double> positions() const {
    return body_rows(3, [](const Body& b, double* r) { put_row(b.x, r); });
  }
  py::array_t<double> orientations() const {
    return body_rows(4,
                     [](const Body& b, double* r) { r[0] = b.q.w(), r[1] = b.q.x(), r[2] = b.q.y(), r[3] = b.q.z(); });
  }
  py::array_t<double> velocities() const {
    return body_rows(3, [](const Body& b, double* r) { put_row(b.velocity(), r); });
  }
  py::array_t<double> angular_velocities() const {
    return body_rows(3, [](const Body& b, double* r) { put_row(b.angular_velocity(), r); });
  }

  void set_positions(const py::handle& a) {
    write_rows(
        a, 3, "positions", true, [](const Body& b, const double* r) { return b.x != row_vec3(r); },
        [](Body& b, const double* r) { b.x = row_vec3(r); });
  }
  void set_orientations(const py::handle& a) {
    write_rows(
        a, 4, "orientations", true,
        [](const Body& b, const double* r) { return b.q.coeffs() != Quat(r[0], r[1], r[2], r[3]).coeffs(); },
        [](Body& b, const double* r) { b.q = Quat(r[0], r[1], r[2], r[3]); },
        [](const double* r) {
          // Kept as given (a read and written back orientation keeps its
          // bits), so it must already be unit.
          const double n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
          return std::abs(n2 - 1.0) <= 1e-6;
        });
  }
  void set_velocities(const py::handle& a) {
    write_rows(
        a, 3, "velocities", false, [](const Body& b, const double* r) { return b.velocity() != row_vec3(r); },
        [](Body& b, const double* r) { b.p = b.mass * row_vec3(r); });
  }
  void set_angular_velocities(const py::handle& a) {
    write_rows(
        a, 3, "angular_velocities", false,
        [](const Body& b, const double* r) { return b.angular_velocity() != row_vec3(r); },
        [](Body& b, const double* r) { b.l = b.inertia_world() * row_vec3(r); });
  }

  Checkpoint state() const {
    check_idle();
    Checkpoint c = capture_checkpoint(world_);
    c.scene = world_.name;
    return c;
  }

  void set_state(const Checkpoint& c) {
    Busy busy(*this);
    if (c.bodies.size() != world_.bodies.size()) {
      throw py::value_error("state: it has " + std::to_string(c.bodies.size()) + " bodies, the simulation " +
                            std::to_string(world_.bodies.size()));
    }
    // The files hold every frame once, in order: another frame would repeat
    // or skip some.
    if (outputs_ && c.frame != world_.frame) {
      throw py::value_error("state: the simulation records into " + outputs_->dir().string() +
                            ", which cannot go from frame " + std::to_string(world_.frame) + " to frame " +
                            std::to_string(c.frame) + "; only a state of frame " + std::to_string(world_.frame) +
                            " can be set");
    }
    const Checkpoint before = capture_checkpoint(world_);
    (void)restore_checkpoint(c, world_);
    refuse_overlaps("state", before);
    restart();
    // The constructor recomputed the accelerations; the state's own go on.
    (void)restore_checkpoint(c, world_);
    // The frames after the state's are no longer this run's.
    while (!history_.empty() && frame_of(history_.back()) > c.frame) history_.pop_back();
  }

  void reset() { set_state(initial_); }

  int body_index(const std::string& name) const {
    for (size_t i = 0; i < world_.bodies.size(); ++i) {
      if (world_.bodies[i].name == name) return static_cast<int>(i);
    }
    throw py::key_error("no body named '" + name + "'");
  }
  std::vector<std::string> body_names() const { return python::body_names(world_); }
  std::vector<std::string> body_kinds() const {
    std::vector<std::string> kinds;
    for (const Body& b : world_.bodies) kinds.emplace_back(to_string(b.kind));
    return kinds;
  }
  py::array_t<double> masses() const {
    py::array_t<double> m(static_cast<py::ssize_t>(world_.bodies.size()));
    auto v = m.mutable_unchecked<1>();
    for (size_t i = 0; i < world_.bodies.size(); ++i) v(static_cast<py::ssize_t>(i)) = world_.bodies[i].mass;
    return m;
  }

  const World& world() const {
    check_idle();
    return world_;
  }

  py::object out() const {
    if (!outputs_) return py::none();
    return py::cast(outputs_->dir());
  }
  py::dict files() const {
    py::dict d;
    if (!outputs_) return d;
    for (const std::string& name : outputs_->file_names()) d[py::str(name)] = py::cast(outputs_->dir() / name);
    return d;
  }
  void write_glb() const {
    check_idle();  // the frame under way adds to the animation
    if (!outputs_) throw py::value_error("write_glb: the simulation has no output folder (Simulation(scene, out=...))");
    if (auto r = outputs_->write_glb(); !r.ok()) throw OutputError(r.error());
  }
  py::dict close() {
    check_idle();  // the frame under way reads closed_ without the GIL
    if (outputs_ && !closed_) {
      write_glb();
      closed_ = true;
    }
    return files();
  }

 private:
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
    return make_rows(world_.bodies.size(), cols, [&](size_t i, double* r) { get(world_.bodies[i], r); });
  }

  void frame() {
    if (closed_) throw OutputError("the simulation was closed: its outputs are complete");
    const FrameStats s = sim_->step();
    history_.push_back(s.values());
    if (outputs_) {
      if (auto r = outputs_->add_frame(world_, history_.back(), sim_->contacts()); !r.ok())
        throw OutputError(r.error());
    }
  }

  void restart() { sim_ = std::make_unique<FrameLoop>(world_); }

  // After a write that moved bodies: the library's check of a scene's start
  // (collision::find_overlaps at the contact tolerance, as the loader's); on
  // an overlap, puts `before` back and raises naming the two bodies.
  void refuse_overlaps(const std::string& what, const Checkpoint& before) {
    const std::vector<collision::Overlap> overlaps =
        collision::find_overlaps(world_, world_.settings.solver.contact_tolerance);
    if (overlaps.empty()) return;
    const collision::Overlap& o = overlaps.front();
    const std::string message = what + ": body '" + world_.bodies[static_cast<size_t>(o.body_a)].name +
                                "' would overlap body '" + world_.bodies[static_cast<size_t>(o.body_b)].name + "' by " +
                                py::str("{:.3g}").format(o.depth).cast<std::string>() + " m (" +
                                std::to_string(overlaps.size()) + " overlapping pair" +
                                (overlaps.size() == 1 ? "" : "s") + "); the state is unchanged";
    (void)restore_checkpoint(before, world_);
    throw py::value_error(message);
  }

  // Writes one row per body from `a`; static and animated bodies must keep
  // their values (they are not the simulation's to move).
  template <typename Differs, typename Set, typename Valid = std::nullptr_t>
  void write_rows(const py::handle& a, size_t cols, const std::string& what, bool moves, Differs differs, Set set,
                  Valid valid = nullptr) {
    Busy busy(*this);
    auto arr = checked_rows(a, world_.bodies.size(), cols, what);
    const double* d = arr.data();
    for (size_t i = 0; i < world_.bodies.size(); ++i) {
      const Body& b = world_.bodies[i];
      if constexpr (!std::is_same_v<Valid, std::nullptr_t>) {
        if (!valid(d + i * cols))
          throw py::value_error(what + ": row " + std::to_string(i) + " (body '" + b.name +
                                "') is not a unit quaternion");
      }
      if (!b.is_dynamic() && differs(b, d + i * cols)) {
        throw py::value_error(what + ": body '" + b.name + "' is " + to_string(b.kind) +
                              "; only dynamic bodies can be set");
      }
    }
    const Checkpoint before = capture_checkpoint(world_);
    for (size_t i = 0; i < world_.bodies.size(); ++i) {
      if (world_.bodies[i].is_dynamic()) set(world_.bodies[i], d + i * cols);
    }
    if (moves) refuse_overlaps(what, before);
    restart();
  }

  World world_;
  std::optional<RunOutputs> outputs_;
  std::unique_ptr<FrameLoop> sim_;
  Checkpoint initial_;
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
                    "The full state (oba.State); setting it goes on as `oba run --resume` from it. With an output "
                    "folder, only a state of the current frame can be set (ValueError otherwise): the files "
                    "hold every frame once, in order.")
      .def("reset", &PySimulation::reset,
           "Goes back to the scene's start: the same frames follow, bit for bit (and stats_history starts again). "
           "With an output folder, only at frame 0.")
      .def_property_readonly("body_names", &PySimulation::body_names)
      .def_property_readonly("body_kinds", &PySimulation::body_kinds,
                             "'dynamic', 'static' or 'animated' for each body.")
      .def_property_readonly("masses", &PySimulation::masses, "(n,) masses, kg (0 for static and animated bodies).")
      .def(
          "state_hash", [](const PySimulation& s) { return oba::state_hash(s.world()); },
          "The state hash of the current state: stats.csv's state_hash after a frame, `oba run --hash` after the "
          "last (docs/outputs.md#the-state-hash).")
      .def("body_index", &PySimulation::body_index, py::arg("name"), "The index of the body called `name` (KeyError).")
      .def_property_readonly(
          "frame", [](const PySimulation& s) { return s.world().frame; }, "Frames completed.")
      .def_property_readonly(
          "time", [](const PySimulation& s) { return s.world().time; }, "Simulated seconds.")
      .def_property_readonly(
          "scene_frames", [](const PySimulation& s) { return s.world().settings.frames; },
          "The number of frames the scene asks for.")
      .def_property_readonly("frame_time", [](const PySimulation& s) { return s.world().settings.frame_time; })
      .def_property_readonly("out", &PySimulation::out, "The output folder, or None.")
      .def_property_readonly("files", &PySimulation::files, "The output files: a dict of file name to path.")
      .def("write_glb", &PySimulation::write_glb, "Writes animation.glb with every frame so far (atomically).")
      .def("close", &PySimulation::close,
           "Writes animation.glb and ends the outputs; returns files. Stepping on is an OutputError.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](PySimulation& s, const py::args&) { s.close(); });
}

}  // namespace oba::python
