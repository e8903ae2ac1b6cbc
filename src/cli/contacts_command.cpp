// oba contacts SCENE --frame K: the close pairs, their separating planes,
// critical vertices and contact points after K frames, as JSON, so that a
// user can see why two bodies do what they do (schema in docs/collision.md).
// The K frames are simulated with the progress of `oba run` on standard
// error; K past the scene's end is refused.
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "commands.h"
#include "interrupt.h"
#include "option_checks.h"
#include "oba/collision/contacts_report.h"
#include "oba/sim/frame_loop.h"
#include "progress.h"
#include "scene_file.h"

namespace oba::cli {
namespace {

struct ContactsOptions {
  std::string scene;
  int frame = 0;
  std::string out;
  bool quiet = false;
};

int contacts(const ContactsOptions& opt) {
  Result<World> loaded = load_command_world(opt.scene);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().c_str());
    return kExitBadInput;
  }
  World world = std::move(loaded).value();
  if (opt.frame > world.settings.frames) {
    std::fprintf(stderr, "oba contacts: --frame %d is after the scene's last frame, %d (%s: \"frames\": %d)\n",
                 opt.frame, world.settings.frames, opt.scene.c_str(), world.settings.frames);
    return kExitUsage;
  }
  FrameLoop sim(world);
  install_interrupt_handler();
  Progress progress(opt.frame, 0, opt.quiet || opt.frame == 0);
  for (int f = 0; f < opt.frame && !interrupt_requested(); ++f) {
    sim.step();
    progress.update(f + 1);
  }
  progress.finish(world.frame);
  if (world.frame < opt.frame) {
    std::fprintf(stderr, "oba contacts: interrupted after frame %d of %d\n", world.frame, opt.frame);
    return kExitInterrupted;
  }
  nlohmann::json report = collision::contacts_report(world);
  report["frame"] = world.frame;
  report["time"] = world.time;
  const std::string text = report.dump(2) + "\n";
  if (opt.out.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return kExitOk;
  }
  std::ofstream file(opt.out);
  file << text;
  if (!file) {
    std::fprintf(stderr, "oba contacts: cannot write %s\n", opt.out.c_str());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void add_contacts_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ContactsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "contacts", "Print the close pairs, separating planes and contact points of one frame as JSON");
  cmd->add_option("scene", opt->scene, "Scene file")->required();
  cmd->add_option("--frame", opt->frame,
                  "Simulate this many frames first, at most the scene's frames (default 0: the start); "
                  "progress on standard error")
      ->check(whole_number());
  cmd->add_option("--out", opt->out, "Write the JSON to this file instead of standard output");
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress output");
  cmd->callback([opt, &exit_code] { exit_code = contacts(*opt); });
}

}  // namespace oba::cli
