// oba contacts SCENE --frame K: the close pairs, their separating planes,
// critical vertices and contact points after K frames, as JSON, so that a
// user can see why two bodies do what they do (schema in docs/collision.md).
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "commands.h"
#include "oba/collision/contacts_report.h"
#include "oba/scene/scene_loader.h"
#include "oba/sim/simulation.h"

namespace oba::cli {
namespace {

struct ContactsOptions {
  std::string scene;
  int frame = 0;
  std::string out;
};

int contacts(const ContactsOptions& opt) {
  Result<World> loaded = load_scene_file(opt.scene);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().c_str());
    return kExitBadInput;
  }
  World world = std::move(loaded).value();
  Simulation sim(world);
  for (int f = 0; f < opt.frame; ++f) sim.step();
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
  cmd->add_option("--frame", opt->frame, "Simulate this many frames first (default 0: the start)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", opt->out, "Write the JSON to this file instead of standard output");
  cmd->callback([opt, &exit_code] { exit_code = contacts(*opt); });
}

}  // namespace oba::cli
