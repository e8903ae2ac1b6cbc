// oba validate SCENE: checks a scene file without simulating it.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "scene_warnings.h"
#include "oba/scene/scene_loader.h"

namespace oba::cli {
namespace {

int validate(const std::string& path) {
  Result<LoadedScene> loaded = read_scene_file(path);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().c_str());
    return kExitBadInput;
  }
  print_scene_warnings(path, loaded.value().warnings);
  std::printf("%s: valid (%zu bodies)\n", path.c_str(), loaded.value().world.bodies.size());
  return kExitOk;
}

}  // namespace

void add_validate_command(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("validate", "Check a scene file and report every problem with its JSON path");
  cmd->add_option("scene", *path, "Scene file")->required();
  cmd->callback([path, &exit_code] { exit_code = validate(*path); });
}

}  // namespace oba::cli
