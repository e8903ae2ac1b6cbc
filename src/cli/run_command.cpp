// oba run SCENE: simulates a scene and writes the animation (.glb), the
// trajectory and the per-frame statistics into the output folder: a user of
// the C++ API (oba::Scene, oba::Simulation and its recording,
// docs/library.md), as the Python module is.
//
// With --checkpoint-every N it also writes the full state every N frames
// (checkpoint.txt, src/oba/io/checkpoint.h); `oba run --resume DIR` rebuilds
// the outputs up to the last checkpoint from the trajectory and statistics
// already in DIR and continues from there, bit for bit as if the run had
// never stopped. To make that possible, a run that checkpoints drops the
// warm-start caches right after each checkpoint (resumed or not), because a
// resumed run starts without them (src/oba/io/checkpoint.h).
//
// With --hash it prints the state hash of the last frame (src/oba/world/state_hash.h)
// on standard output, the number of stats.csv's state_hash column.
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "interrupt.h"
#include "oba/api/simulation_impl.h"
#include "oba/io/checkpoint.h"
#include "oba/sim/qp_log.h"
#include "option_checks.h"
#include "progress.h"
#include "scene_file.h"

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
  bool hash = false;
  std::string dump_qp;
  // The hybrid's settings over the scene's (section 3.5), when given.
  std::optional<int> c_max;
  std::optional<double> v_min;
  std::optional<int> threads;  // over the scene's solver.threads
};

int fail(const std::string& why, int code) {
  std::fprintf(stderr, "oba run: %s\n", why.c_str());
  return code;
}

int fail(const std::string& what, const std::string& why, int code) { return fail(what + ": " + why, code); }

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
    // The earlier frames' contact rows would be missing.
    if (opt.contacts && !checkpoint->contacts)
      return fail("resume " + out.string(),
                  "--contacts: the run was started without it, so contacts.csv lacks its first " +
                      std::to_string(checkpoint->frame) + " frames; rerun the scene with --contacts",
                  kExitUsage);
  } else {
    out = opt.out.empty() ? std::filesystem::path("out") / std::filesystem::path(opt.scene).stem()
                          : std::filesystem::path(opt.out);
  }

  Result<oba::Scene> loaded = load_command_scene(scene);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().c_str());
    return kExitBadInput;
  }
  oba::Scene& run_scene = loaded.value();
  SimulationSettings settings = run_scene.settings();
  if (opt.c_max) settings.solver.hybrid_max_collisions = *opt.c_max;
  if (opt.v_min) settings.solver.hybrid_min_velocity = *opt.v_min;
  if (opt.threads) settings.solver.threads = *opt.threads;
  if (Status r = run_scene.set_settings(settings); !r.ok()) return fail(r.error(), kExitUsage);
  // A resumed run writes contacts.csv as the run it continues did.
  const bool contacts = checkpoint ? checkpoint->contacts : opt.contacts;
  const int frames = opt.frames >= 0 ? opt.frames : checkpoint ? checkpoint->frames_total : settings.frames;

  Result<Simulation> created = Simulation::create(run_scene);
  if (!created.ok()) return fail(created.error(), kExitBadInput);
  Simulation& sim = created.value();
  if (checkpoint) {
    if (Status r = Simulation::Impl::of(sim).resume_recording(out, *checkpoint); !r.ok())
      return fail("resume " + out.string(), r.error(), kExitBadInput);
  } else if (Status r = sim.record(out, contacts); !r.ok()) {
    return fail(r.error(), kExitFailure);
  }
  auto write_glb = [&]() -> bool {
    const Status r = sim.write_animation();
    if (!r.ok()) fail(r.error(), kExitFailure);
    return r.ok();
  };
  const std::string scene_abs = std::filesystem::absolute(scene).string();

  QpLog qp_log;
  if (!opt.dump_qp.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(opt.dump_qp, ec);
    if (ec) return fail(opt.dump_qp, ec.message(), kExitFailure);
    qp_log.dump_dir = opt.dump_qp;
    // The frame loop inside the API's simulation (api/simulation_impl.h).
    Simulation::Impl::of(sim).loop->set_qp_log(&qp_log);
  }

  install_interrupt_handler();
  Progress progress(frames, opt.progress_every, opt.quiet);
  int done = sim.frame();
  while (done < frames && !interrupt_requested()) {
    if (Result<FrameStats> r = sim.step(); !r.ok()) return fail(r.error(), kExitFailure);
    ++done;
    qp_log.records.clear();  // only the dump is kept
    // Rewrite the animation now and then, so that even a killed run leaves
    // a valid .glb of its earlier frames (each write is atomic).
    if (opt.glb_every > 0 && done % opt.glb_every == 0 && done < frames && !write_glb()) return kExitFailure;
    // The checkpoint comes after this frame's rows are flushed, so the
    // outputs always reach at least its frame; taking it drops the warm
    // starts, as the resumed run starts without them.
    if (checkpoint_every > 0 && done % checkpoint_every == 0 && done < frames) {
      Checkpoint cp = Simulation::Impl::of(sim).take_checkpoint();
      cp.scene = scene_abs;
      cp.frames_total = frames;
      cp.checkpoint_every = checkpoint_every;
      cp.contacts = contacts;
      if (auto r = write_checkpoint(out / kCheckpointFile, cp); !r.ok())
        return fail("checkpoint", r.error(), kExitFailure);
    }
    progress.update(done);
  }
  progress.finish(done);
  if (!write_glb()) return kExitFailure;
  if (opt.hash) std::printf("%" PRIu64 "\n", sim.state_hash());
  if (!opt.quiet) {
    std::string files;
    for (const std::filesystem::path& f : sim.recorded_files()) {
      files += (files.empty() ? "" : ", ") + f.filename().string();
    }
    std::fprintf(stderr, "wrote %s/{%s}\n", out.string().c_str(), files.c_str());
  }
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
  cmd->add_flag("--hash", opt->hash,
                "Print the state hash of the last frame on standard output (stats.csv's state_hash, docs/outputs.md)");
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
  // The thread count never changes the results, so a resume may take another.
  cmd->add_option("--threads", opt->threads,
                  "Threads that solve the islands of a frame (0: all cores; overrides the scene's solver.threads; "
                  "the results do not depend on it)")
      ->check(whole_number(0, 1024));
  cmd->callback([opt, &exit_code] { exit_code = run(*opt); });
}

}  // namespace oba::cli
