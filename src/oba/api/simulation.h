// oba::Simulation: one run of a scene, stepped a frame at a time (public
// API, docs/library.md).
//
//   oba::Result<oba::Simulation> sim = oba::Simulation::create(scene);
//   if (!sim) { std::cerr << sim.error(); return 1; }
//   (void)sim.value().record("out");           // what `oba run` writes, optional
//   oba::Result<oba::FrameStats> last = sim.value().step(60);
//   oba::BodyState cube = sim.value().body(id).value();
//
// Each frame is the paper's: positions by iterated QPs without overlap,
// contact points, impulses, accelerations (docs/frame-loop.md); the same
// scene and settings give bit-identical frames for any number of threads.
// Nothing here throws for bad input: it comes back as an Error. A moved-from
// simulation may only be assigned to or destroyed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "oba/api/scene.h"
#include "oba/geometry/types.h"
#include "oba/sim/frame_stats.h"
#include "oba/util/result.h"
#include "oba/world/definitions.h"

namespace oba {

// A body's state at the end of a frame, in world coordinates.
struct BodyState {
  Vec3 position = Vec3::Zero();          // the centre of mass, m
  Quat orientation = Quat::Identity();   // unit, body to world
  Vec3 velocity = Vec3::Zero();          // of the centre of mass, m/s
  Vec3 angular_velocity = Vec3::Zero();  // rad/s, world axes
};

// A contact point of the last frame at its final positions (section 3.2).
struct ContactPoint {
  BodyId a, b;
  Vec3 point = Vec3::Zero();   // m
  Vec3 normal = Vec3::Zero();  // unit, from a to b
};

class Simulation {
 public:
  // A run of `scene` from its start: refused when the scene has no body, or
  // when two bodies overlap at the start deeper than the overlap tolerance
  // times the smaller diameter, naming them and the depth, as the loader
  // refuses such a file. The first frame's accelerations come from the
  // contacts at the start.
  static Result<Simulation> create(const Scene& scene);
  ~Simulation();
  Simulation(Simulation&& other) noexcept;
  Simulation& operator=(Simulation&& other) noexcept;

  // Writes the outputs of `oba run` into `dir` (created when missing) from
  // this frame on: animation.glb, trajectory.csv, stats.csv and, with
  // `contacts`, contacts.csv (docs/outputs.md), through the same code as the
  // command, so the same run gives the same bytes. The trajectory and the
  // statistics are written a frame at a time; animation.glb by
  // write_animation(), stop_recording() and when the simulation is destroyed.
  Status record(const std::filesystem::path& dir, bool contacts = false);
  // Takes up a run recorded into `dir` that stopped after `checkpoint` was
  // taken (its text, as checkpoint() gives it, of a simulation of this
  // scene): the files there are rewritten up to the checkpoint's frame (a
  // killed run may have written later frames), the state is the
  // checkpoint's, and the recording goes on from it, bit for bit as if the
  // run had never stopped (`oba run --resume`). contacts.csv goes on when the
  // run wrote it. Refused when the simulation records already.
  Status resume_recording(const std::filesystem::path& dir, std::string_view checkpoint);
  // Writes animation.glb with every frame recorded so far (atomically).
  Status write_animation() const;
  // Writes animation.glb and ends the recording: the files are complete,
  // and later frames are not recorded.
  Status stop_recording();
  // The files being recorded, animation.glb first (none when not recording).
  std::vector<std::filesystem::path> recorded_files() const;

  // Advances `frames` frames (>= 0) and returns the statistics of the last
  // (those of the current frame when `frames` is 0). Fails when an output
  // file cannot be written: that frame was taken, the recording ends there
  // (its files hold the frames before it, animation.glb included) and no
  // later frame is taken.
  Result<FrameStats> step(int frames = 1);

  int frame() const;    // frames completed
  double time() const;  // simulated seconds
  // The statistics of the last frame stepped (all zero before the first).
  const FrameStats& stats() const;
  // stats.csv's state_hash of the current state (docs/outputs.md).
  std::uint64_t state_hash() const;

  int body_count() const;
  std::optional<BodyId> find_body(std::string_view name) const;
  std::string body_name(BodyId body) const;  // "" for an id that names no body
  Result<BodyKind> body_kind(BodyId body) const;
  Result<double> mass(BodyId body) const;  // kg; 0 for static and animated bodies
  Result<BodyState> body(BodyId body) const;
  std::vector<BodyState> bodies() const;  // one per body, in id order
  std::vector<ContactPoint> contacts() const;

  // Writes the state of every body (one per body, in id order). Checked as
  // a scene's start is: positions within ±1e6 m, velocities and angular
  // velocities within ±1e5, unit quaternions (within 1e-6), static and
  // animated bodies left as they are, and no two bodies overlapping beyond
  // the overlap tolerance; every problem is in the error, each at
  // "/bodies/<index>/<field>"; refused, nothing changes. A field equal to the body's
  // current value keeps its bits. The frame loop then starts again from the
  // new state, as a simulation started from it would.
  Status set_bodies(std::span<const BodyState> states);
  Status set_body(BodyId body, const BodyState& state);

  // The whole state after this frame as a checkpoint's text
  // (io/checkpoint.h: hex floats, so it reads back to the same bits), and
  // back: a restored simulation goes on exactly as `oba run --resume` from
  // that checkpoint. Taking one drops the warm starts between frames, as
  // `oba run --checkpoint-every` does, so that this run and every run
  // restored from it compute the same frames bit for bit. While recording,
  // only a checkpoint of the current frame can be restored: the files hold
  // each frame once.
  std::string checkpoint();
  Status restore(std::string_view checkpoint);
  Status save_checkpoint(const std::filesystem::path& file);
  Status load_checkpoint(const std::filesystem::path& file);
  // Back to the scene's start (while recording, only at frame 0).
  Status reset();

  struct Impl;  // api/simulation_impl.h, not installed

 private:
  explicit Simulation(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace oba
