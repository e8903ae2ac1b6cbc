// What an oba::Simulation holds: the world, its frame loop and its
// recording. Not installed: the API's own files and the in-tree command and
// Python package see it (the command's --dump-qp reaches the frame loop
// through it), a program embedding oba does not.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "oba/api/simulation.h"
#include "oba/scene/overlap_validation.h"
#include "oba/scene/value_checks.h"
#include "oba/io/checkpoint.h"
#include "oba/io/run_outputs.h"
#include "oba/sim/frame_loop.h"
#include "oba/world/world.h"

namespace oba {

struct Simulation::Impl {
  static Impl& of(Simulation& sim) { return *sim.impl_; }

  explicit Impl(World w) : world(std::move(w)), loop(std::make_unique<FrameLoop>(world)) {
    initial = capture_checkpoint(world);
  }
  // The frame loop holds a reference to `world`: the Impl stays where it is.
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  // A simulation that goes while recording still leaves its animation.
  ~Impl() {
    if (outputs) (void)outputs->write_glb();
  }

  bool has(BodyId id) const { return id.valid() && static_cast<size_t>(id.index) < world.bodies.size(); }
  const Body& body(BodyId id) const { return world.bodies[static_cast<size_t>(id.index)]; }
  Error no_body(BodyId id) const {
    return Error{"no body has id " + std::to_string(id.index) + " (the scene has " +
                 std::to_string(world.bodies.size()) + ")"};
  }

  // The frame loop anew on the present state, as a simulation started from
  // it: accelerations from its contacts, no warm starts.
  void restart() { loop = std::make_unique<FrameLoop>(world); }
  // The frame loop anew on `c`'s state, its accelerations the checkpoint's
  // own: what `oba run --resume` does.
  void restart_from(const Checkpoint& c) {
    (void)restore_checkpoint(c, world);
    restart();
    (void)restore_checkpoint(c, world);
    loop->reset_caches();
    last = FrameStats{};
  }

  // What a checkpoint must be to be restored into this simulation, checked
  // as a written state is: finite numbers, positions within ±1e6 m, unit
  // quaternions, static bodies where they are. Every problem, each at
  // "/bodies/<i>/<field>".
  Status check_checkpoint(const Checkpoint& c) const {
    scene::Diagnostics d("checkpoint");
    if (c.bodies.size() != world.bodies.size()) {
      d.error("/bodies", "it has " + std::to_string(c.bodies.size()) + " bodies, the simulation " +
                             std::to_string(world.bodies.size()));
      return d.to_error();
    }
    if (c.frame < 0) d.error("/frame", "must not be negative, got " + std::to_string(c.frame));
    for (size_t i = 0; i < c.bodies.size(); ++i) {
      const CheckpointBody& b = c.bodies[i];
      scene::ValueChecks v(d, scene::child_pointer("/bodies", i));
      v.vec3("position", b.x, scene::Range::kCoordinate);
      v.report("orientation", scene::unit_quaternion_problem(b.q));
      for (const auto& [key, value] : {std::pair{"momentum", b.p}, {"angular_momentum", b.l}, {"acceleration", b.a},
                                       {"angular_acceleration", b.alpha}, {"path_velocity", b.kinematic_v},
                                       {"path_angular_velocity", b.kinematic_omega}}) {
        v.vec3(key, value, scene::Range::kAny);
      }
      const Body& now = world.bodies[i];
      if (now.kind == BodyKind::kStatic && (b.x != now.x || b.q.coeffs() != now.q.coeffs())) {
        v.report("", "body '" + now.name + "' is static: the checkpoint moves it");
      }
    }
    if (!d.empty()) return d.to_error();
    return Done{};
  }

  // After a write that moved bodies: the check of a scene's start
  // (scene::start_overlaps, the loader's); on an overlap, puts `before`
  // back and says which bodies.
  Status refuse_overlaps(const Checkpoint& before) {
    const std::vector<collision::Overlap> overlaps = scene::start_overlaps(world);
    if (overlaps.empty()) return Done{};
    const collision::Overlap& o = overlaps.front();
    std::ostringstream m;
    m.precision(3);
    m << "body '" << world.bodies[static_cast<size_t>(o.body_a)].name << "' would overlap body '"
      << world.bodies[static_cast<size_t>(o.body_b)].name << "' by " << o.depth << " m (" << overlaps.size()
      << " overlapping pair" << (overlaps.size() == 1 ? "" : "s") << "); the state is unchanged";
    (void)restore_checkpoint(before, world);
    return Error{m.str()};
  }

  // Puts `c`'s state in, checked (check_checkpoint, the overlaps), and
  // starts the frame loop again from it: Simulation::restore,
  // load_checkpoint and reset, and the Python package's state.
  Status restore(const Checkpoint& c) {
    if (Status r = check_checkpoint(c); !r) return r;
    // The files hold every frame once, in order: another frame would repeat or skip some.
    if (outputs && c.frame != world.frame) {
      return Error{"the simulation records into " + outputs->dir().string() + ", which cannot go from frame " +
                   std::to_string(world.frame) + " to frame " + std::to_string(c.frame) +
                   "; only the state of frame " + std::to_string(world.frame) + " can be restored"};
    }
    const Checkpoint before = capture_checkpoint(world);
    (void)restore_checkpoint(c, world);
    if (Status r = refuse_overlaps(before); !r) return r;
    restart_from(c);
    return Done{};
  }

  // Simulation::resume_recording of a parsed checkpoint (`oba run --resume`
  // has it parsed already).
  Status resume_recording(const std::filesystem::path& dir, const Checkpoint& c) {
    if (Status r = not_recording(); !r) return r;
    if (Status r = check_checkpoint(c); !r) return r;
    // The files up to the checkpoint are rewritten from those in `dir`, on
    // the scene's start (RunOutputs::resume takes the world from there), in
    // a copy: refused, the simulation is as it was.
    World start = world;
    (void)restore_checkpoint(initial, start);
    Result<RunOutputs> resumed = RunOutputs::resume(dir, c, start, FrameStats::kColumns);
    if (!resumed) return resumed.failure();
    outputs.emplace(std::move(resumed).value());
    records_contacts = c.contacts;
    restart_from(c);
    return Done{};
  }

  // Refuses a second recording.
  Status not_recording() const {
    if (outputs) return Error{"the simulation already records into " + outputs->dir().string()};
    return Done{};
  }

  // The state now; the warm starts are dropped, as `oba run
  // --checkpoint-every` drops them, so that this run and any restored from
  // the checkpoint compute the same frames.
  Checkpoint take_checkpoint() {
    Checkpoint c = capture_checkpoint(world);
    c.scene = world.name;
    c.frames_total = world.settings.frames;
    c.contacts = outputs.has_value() && records_contacts;
    loop->reset_caches();
    return c;
  }

  World world;
  std::unique_ptr<FrameLoop> loop;
  Checkpoint initial;
  std::optional<RunOutputs> outputs;
  bool records_contacts = false;  // outputs has contacts.csv
  FrameStats last;
};

}  // namespace oba
