// oba run SCENE: simulates a scene and writes the animation (.glb), the
// trajectory and the per-frame statistics into the output folder.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "interrupt.h"
#include "oba/io/gltf_recorder.h"
#include "oba/io/stats_writer.h"
#include "oba/io/trajectory_writer.h"
#include "oba/scene/scene_loader.h"
#include "oba/sim/simulation.h"
#include "progress.h"

namespace oba::cli {
namespace {

struct RunOptions {
  std::string scene;
  std::string out;
  int frames = -1;
  int progress_every = 0;
  int glb_every = 300;
  bool quiet = false;
};

int fail(const std::string& what, const std::string& why, int code) {
  std::fprintf(stderr, "oba run: %s: %s\n", what.c_str(), why.c_str());
  return code;
}

int run(const RunOptions& opt) {
  Result<World> loaded = load_scene_file(opt.scene);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().c_str());
    return kExitBadInput;
  }
  World world = std::move(loaded).value();
  const int frames = opt.frames >= 0 ? opt.frames : world.settings.frames;

  const std::filesystem::path out =
      opt.out.empty() ? std::filesystem::path("out") / std::filesystem::path(opt.scene).stem()
                      : std::filesystem::path(opt.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return fail(out.string(), ec.message(), kExitFailure);

  auto trajectory = TrajectoryWriter::create(out / "trajectory.csv", world);
  if (!trajectory.ok()) return fail("trajectory", trajectory.error(), kExitFailure);
  auto stats = StatsWriter::create(out / "stats.csv", FrameStats::kColumns);
  if (!stats.ok()) return fail("statistics", stats.error(), kExitFailure);

  Simulation sim(world);
  GltfRecorder recorder(world);
  if (auto r = trajectory.value().write_frame(world); !r.ok()) return fail("trajectory", r.error(), kExitFailure);
  const std::filesystem::path glb = out / "animation.glb";
  auto write_glb = [&]() -> bool {
    auto r = recorder.write(glb);
    if (!r.ok()) std::fprintf(stderr, "oba run: %s: %s\n", glb.string().c_str(), r.error().c_str());
    return r.ok();
  };

  install_interrupt_handler();
  Progress progress(frames, opt.progress_every, opt.quiet);
  int done = 0;
  while (done < frames && !interrupt_requested()) {
    const FrameStats s = sim.step();
    ++done;
    recorder.add_frame(world);
    if (auto r = trajectory.value().write_frame(world); !r.ok()) return fail("trajectory", r.error(), kExitFailure);
    const auto values = s.values();
    if (auto r = stats.value().write_row(values); !r.ok()) return fail("statistics", r.error(), kExitFailure);
    // Rewrite the animation now and then, so that even a killed run leaves
    // a valid .glb of its earlier frames (each write is atomic).
    if (opt.glb_every > 0 && done % opt.glb_every == 0 && done < frames && !write_glb()) return kExitFailure;
    progress.update(done);
  }
  progress.finish(done);
  if (!write_glb()) return kExitFailure;
  if (!opt.quiet) std::fprintf(stderr, "wrote %s/{animation.glb, trajectory.csv, stats.csv}\n", out.string().c_str());
  if (done < frames) {
    std::fprintf(stderr, "oba run: interrupted after frame %d of %d; outputs are valid up to it\n", done, frames);
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Simulate a scene and write its animation, trajectory and statistics");
  cmd->add_option("scene", opt->scene, "Scene file (JSON, see docs/scene-format.md)")->required();
  cmd->add_option("--frames", opt->frames, "Number of frames to simulate (default: the scene's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", opt->out, "Output folder (default: out/<scene name>)");
  cmd->add_option("--progress-every", opt->progress_every,
                  "When standard error is not a terminal, print a progress line every N frames")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--glb-every", opt->glb_every, "Rewrite the .glb every N frames during the run (0: only at the end)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress output");
  cmd->callback([opt, &exit_code] { exit_code = run(*opt); });
}

}  // namespace oba::cli
