// oba run SCENE: simulates a scene and writes the animation (.glb), the
// trajectory and the per-frame statistics into the output folder.
//
// With --checkpoint-every N it also writes the full state every N frames
// (checkpoint.txt, src/oba/io/checkpoint.h); `oba run --resume DIR` rebuilds
// the outputs up to the last checkpoint from the trajectory and statistics
// already in DIR and continues from there, bit for bit as if the run had
// never stopped. To make that possible, a run that checkpoints drops the
// warm-start caches right after each checkpoint (resumed or not), because a
// resumed run starts without them (src/oba/io/checkpoint.h).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "interrupt.h"
#include "oba/io/checkpoint.h"
#include "oba/io/gltf_recorder.h"
#include "oba/io/stats_reader.h"
#include "oba/io/csv.h"
#include "oba/io/stats_writer.h"
#include "oba/io/stream_file.h"
#include "oba/io/trajectory_reader.h"
#include "oba/io/trajectory_writer.h"
#include "oba/scene/scene_loader.h"
#include "oba/sim/qp_log.h"
#include "oba/sim/simulation.h"
#include "option_checks.h"
#include "progress.h"
#include "scene_warnings.h"

namespace oba::cli {
namespace {

constexpr const char* kCheckpointFile = "checkpoint.txt";

struct RunOptions {
  std::string scene;
  std::string out;
  std::string resume;
  int frames = -1;
  int progress_every = 0;
  int glb_every = 300;
  int checkpoint_every = 0;
  bool quiet = false;
  bool contacts = false;
  std::string dump_qp;
  // The hybrid's settings over the scene's (section 3.5), when given.
  std::optional<int> c_max;
  std::optional<double> v_min;
};

// contacts.csv: every contact point of every frame, for the viewer
// (docs/outputs.md): frame,body_a,body_b,px,py,pz,nx,ny,nz in scene axes.
std::string contact_rows(const World& world, const std::vector<collision::Contact>& contacts) {
  std::string text;
  for (const collision::Contact& c : contacts) {
    csv::append_integer(text, world.frame);
    for (int body : {c.body_a, c.body_b}) {
      text += ',';
      csv::append_field(text, world.bodies[static_cast<size_t>(body)].name);
    }
    for (const Vec3* v : {&c.point, &c.n}) {
      for (int k = 0; k < 3; ++k) {
        text += ',';
        csv::append_number(text, (*v)[k]);
      }
    }
    text += '\n';
  }
  return text;
}

int fail(const std::string& what, const std::string& why, int code) {
  std::fprintf(stderr, "oba run: %s: %s\n", what.c_str(), why.c_str());
  return code;
}

// The writers of a run, open on the output folder.
struct Outputs {
  TrajectoryWriter trajectory;
  StatsWriter stats;
};

// Rewrites DIR's trajectory and statistics up to the checkpoint's frame
// (a killed run may have written later frames, which the resumed run
// recomputes) and feeds those frames to the recorder. `world` is the scene
// freshly loaded; it is left at the checkpoint's frame. The new files are
// written beside the old ones and renamed over them, so a crash here loses
// nothing.
Result<Outputs> rebuild_outputs(const std::filesystem::path& out, const Checkpoint& cp, World& world,
                                GltfRecorder& recorder) {
  Result<Trajectory> old_trajectory = read_trajectory(out / "trajectory.csv");
  if (!old_trajectory.ok()) return Error{"trajectory.csv: " + old_trajectory.error()};
  Result<StatsTable> old_stats = read_stats(out / "stats.csv");
  if (!old_stats.ok()) return Error{"stats.csv: " + old_stats.error()};
  const Trajectory& t = old_trajectory.value();
  const StatsTable& s = old_stats.value();
  const size_t frames = static_cast<size_t>(cp.frame);
  if (t.frames.size() < frames + 1 || s.rows.size() < frames)
    return Error{"the outputs end before the checkpoint's frame " + std::to_string(cp.frame)};

  const std::filesystem::path trajectory_tmp = out / "trajectory.csv.resume";
  const std::filesystem::path stats_tmp = out / "stats.csv.resume";
  auto trajectory = TrajectoryWriter::create(trajectory_tmp, world);
  if (!trajectory.ok()) return Error{"trajectory: " + trajectory.error()};
  auto stats = StatsWriter::create(stats_tmp, FrameStats::kColumns);
  if (!stats.ok()) return Error{"statistics: " + stats.error()};
  if (auto r = trajectory.value().write_frame(world); !r.ok()) return Error{"trajectory: " + r.error()};
  for (size_t f = 1; f <= frames; ++f) {
    const TrajectoryFrame& tf = t.frames[f];
    if (tf.bodies.size() != world.bodies.size()) return Error{"trajectory.csv is of another scene"};
    world.frame = tf.frame;
    world.time = tf.time;
    for (size_t i = 0; i < world.bodies.size(); ++i) {
      Body& b = world.bodies[i];
      const BodySample& x = tf.bodies[i];
      b.x = x.x;
      b.q = x.q;
      b.p = x.p;
      b.l = x.l;
      if (!b.is_dynamic()) {
        b.kinematic_v = x.v;
        b.kinematic_omega = x.omega;
      }
    }
    if (auto r = trajectory.value().write_frame(world); !r.ok()) return Error{"trajectory: " + r.error()};
    if (auto r = stats.value().write_row(s.rows[f - 1]); !r.ok()) return Error{"statistics: " + r.error()};
    recorder.add_frame(world);
  }
  std::error_code ec;
  std::filesystem::rename(trajectory_tmp, out / "trajectory.csv", ec);
  if (!ec) std::filesystem::rename(stats_tmp, out / "stats.csv", ec);
  if (ec) return Error{ec.message()};
  return Outputs{std::move(trajectory).value(), std::move(stats).value()};
}

int run(const RunOptions& opt) {
  if (opt.resume.empty() == opt.scene.empty()) {
    std::fprintf(stderr, "oba run: give either a SCENE or --resume DIR\n");
    return kExitUsage;
  }
  std::optional<Checkpoint> checkpoint;
  std::filesystem::path out;
  std::string scene = opt.scene;
  int checkpoint_every = opt.checkpoint_every;
  if (!opt.resume.empty()) {
    out = opt.resume;
    Result<Checkpoint> cp = read_checkpoint(out / kCheckpointFile);
    if (!cp.ok()) return fail("resume", cp.error(), kExitBadInput);
    checkpoint = std::move(cp).value();
    scene = checkpoint->scene;
    checkpoint_every = checkpoint->checkpoint_every;
  } else {
    out = opt.out.empty() ? std::filesystem::path("out") / std::filesystem::path(opt.scene).stem()
                          : std::filesystem::path(opt.out);
  }

  Result<LoadedScene> loaded = read_scene_file(scene);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().c_str());
    return kExitBadInput;
  }
  print_scene_warnings(scene, loaded.value().warnings);
  World world = std::move(loaded).value().world;
  if (opt.c_max) world.settings.solver.hybrid_max_collisions = *opt.c_max;
  if (opt.v_min) world.settings.solver.hybrid_min_velocity = *opt.v_min;
  const int frames = opt.frames >= 0 ? opt.frames : checkpoint ? checkpoint->frames_total : world.settings.frames;

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return fail(out.string(), ec.message(), kExitFailure);

  GltfRecorder recorder(world);
  std::optional<Outputs> outputs;
  if (checkpoint) {
    Result<Outputs> rebuilt = rebuild_outputs(out, *checkpoint, world, recorder);
    if (!rebuilt.ok()) return fail("resume " + out.string(), rebuilt.error(), kExitBadInput);
    outputs.emplace(std::move(rebuilt).value());
  } else {
    auto trajectory = TrajectoryWriter::create(out / "trajectory.csv", world);
    if (!trajectory.ok()) return fail("trajectory", trajectory.error(), kExitFailure);
    auto stats = StatsWriter::create(out / "stats.csv", FrameStats::kColumns);
    if (!stats.ok()) return fail("statistics", stats.error(), kExitFailure);
    outputs.emplace(Outputs{std::move(trajectory).value(), std::move(stats).value()});
    if (auto r = outputs->trajectory.write_frame(world); !r.ok()) return fail("trajectory", r.error(), kExitFailure);
  }

  Simulation sim(world);
  // After the constructor, whose starting accelerations the checkpoint replaces.
  if (checkpoint) {
    if (auto r = restore_checkpoint(*checkpoint, world); !r.ok()) return fail("resume", r.error(), kExitBadInput);
  }
  const std::filesystem::path glb = out / "animation.glb";
  auto write_glb = [&]() -> bool {
    auto r = recorder.write(glb);
    if (!r.ok()) std::fprintf(stderr, "oba run: %s: %s\n", glb.string().c_str(), r.error().c_str());
    return r.ok();
  };
  const std::string scene_abs = std::filesystem::absolute(scene).string();

  std::optional<StreamFile> contacts_file;
  if (opt.contacts) {
    auto f = StreamFile::create(out / "contacts.csv");
    if (!f.ok()) return fail("contacts", f.error(), kExitFailure);
    contacts_file.emplace(std::move(f).value());
    if (auto r = contacts_file->append("frame,body_a,body_b,px,py,pz,nx,ny,nz\n"); !r.ok()) {
      return fail("contacts", r.error(), kExitFailure);
    }
  }
  QpLog qp_log;
  if (!opt.dump_qp.empty()) {
    std::filesystem::create_directories(opt.dump_qp, ec);
    if (ec) return fail(opt.dump_qp, ec.message(), kExitFailure);
    qp_log.dump_dir = opt.dump_qp;
    sim.set_qp_log(&qp_log);
  }

  install_interrupt_handler();
  Progress progress(frames, opt.progress_every, opt.quiet);
  int done = world.frame;
  while (done < frames && !interrupt_requested()) {
    const FrameStats s = sim.step();
    ++done;
    recorder.add_frame(world);
    if (auto r = outputs->trajectory.write_frame(world); !r.ok()) return fail("trajectory", r.error(), kExitFailure);
    const auto values = s.values();
    if (auto r = outputs->stats.write_row(values); !r.ok()) return fail("statistics", r.error(), kExitFailure);
    if (contacts_file) {
      if (auto r = contacts_file->append(contact_rows(world, sim.contacts())); !r.ok()) {
        return fail("contacts", r.error(), kExitFailure);
      }
    }
    qp_log.records.clear();  // only the dump is kept
    // Rewrite the animation now and then, so that even a killed run leaves
    // a valid .glb of its earlier frames (each write is atomic).
    if (opt.glb_every > 0 && done % opt.glb_every == 0 && done < frames && !write_glb()) return kExitFailure;
    // The checkpoint comes after this frame's rows are flushed, so the
    // outputs always reach at least its frame.
    if (checkpoint_every > 0 && done % checkpoint_every == 0 && done < frames) {
      Checkpoint cp = capture_checkpoint(world);
      cp.scene = scene_abs;
      cp.frames_total = frames;
      cp.checkpoint_every = checkpoint_every;
      if (auto r = write_checkpoint(out / kCheckpointFile, cp); !r.ok()) return fail("checkpoint", r.error(), kExitFailure);
      sim.reset_caches();
    }
    progress.update(done);
  }
  progress.finish(done);
  if (!write_glb()) return kExitFailure;
  if (!opt.quiet) std::fprintf(stderr, "wrote %s/{animation.glb, trajectory.csv, stats.csv}\n", out.string().c_str());
  if (done < frames) {
    std::fprintf(stderr, "oba run: interrupted after frame %d of %d; outputs are valid up to it\n", done, frames);
    if (checkpoint_every > 0)
      std::fprintf(stderr, "oba run: `oba run --resume %s` continues from the last checkpoint\n", out.string().c_str());
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Simulate a scene and write its animation, trajectory and statistics");
  cmd->add_option("scene", opt->scene, "Scene file (JSON, see docs/scene-format.md)");
  cmd->add_option("--frames", opt->frames, "Number of frames to simulate (default: the scene's, or the resumed run's)")
      ->check(whole_number());
  cmd->add_option("--out", opt->out, "Output folder (default: out/<scene name>)");
  cmd->add_option("--progress-every", opt->progress_every,
                  "When standard error is not a terminal, print a progress line every N frames "
                  "(and after any frame that ends 30 s after the last line)")
      ->check(whole_number());
  cmd->add_option("--glb-every", opt->glb_every,
                  "Rewrite the .glb every N frames during the run, so that a stopped run leaves one (0: only at the end)")
      ->capture_default_str()
      ->check(whole_number());
  cmd->add_option("--checkpoint-every", opt->checkpoint_every,
                  "Write the full state to OUT/checkpoint.txt every N frames (0: never)")
      ->check(whole_number());
  cmd->add_option("--resume", opt->resume,
                  "Continue the run in this output folder from its last checkpoint, instead of starting a SCENE")
      ->excludes("--out")
      ->excludes("--checkpoint-every");
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress output");
  cmd->add_flag("--contacts", opt->contacts,
                "Also write contacts.csv: every contact point and normal of every frame (for oba view)");
  cmd->add_option("--dump-qp", opt->dump_qp,
                  "Write every QP of every stage into this folder as QPS files (replay with oba qp solve)");
  // A resumed run reads its settings from the scene file alone, so the
  // overrides cannot take part in a checkpointed run.
  cmd->add_option("--c-max", opt->c_max,
                  "Hybrid: collisions per pair of bodies and frame resolved by retroactive detection "
                  "(0: pure OBA; overrides the scene's solver.hybrid.c_max)")
      ->check(whole_number(0, 1000000))
      ->excludes("--resume")
      ->excludes("--checkpoint-every");
  cmd->add_option("--v-min", opt->v_min,
                  "Hybrid: slower collisions (m/s) are left to OBA (overrides the scene's solver.hybrid.v_min)")
      ->check(non_negative_number())
      ->excludes("--resume")
      ->excludes("--checkpoint-every");
  cmd->callback([opt, &exit_code] { exit_code = run(*opt); });
}

}  // namespace oba::cli
