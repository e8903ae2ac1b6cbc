// oba validate SCENE [--json]: checks a scene file without simulating it.
// With --json, one object on standard output (docs/cli.md):
//   {"file", "valid", "bodies" (when valid), "errors": [...], "warnings": [...]}
// each error {"pointer"} or {"line", "column"} (or neither: the whole file)
// with its "message".
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "scene_file.h"
#include "oba/scene/scene_loader.h"

namespace oba::cli {
namespace {

struct ValidateOptions {
  std::string scene;
  bool json = false;
};

nlohmann::ordered_json problem_json(const scene::Problem& p) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (p.pointer) j["pointer"] = *p.pointer;
  if (p.line > 0) {
    j["line"] = p.line;
    j["column"] = p.column;
  }
  j["message"] = p.reason;
  return j;
}

int validate(const ValidateOptions& opt) {
  const SceneCheck check = check_scene_file(opt.scene);
  if (opt.json) {
    nlohmann::ordered_json out = {{"file", opt.scene}, {"valid", check.world.has_value()}};
    if (check.world) out["bodies"] = check.world->bodies.size();
    out["errors"] = nlohmann::ordered_json::array();
    for (const scene::Problem& p : check.errors) out["errors"].push_back(problem_json(p));
    out["warnings"] = warnings_json(check.warnings);
    // Names and keys come from the file: replace what is not UTF-8 rather than throw.
    std::cout << out.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
  } else if (check.world) {
    print_scene_warnings(opt.scene, check.warnings);
    std::printf("%s: valid (%zu bodies)\n", opt.scene.c_str(), check.world->bodies.size());
  } else {
    std::fprintf(stderr, "%s\n", check.message.c_str());
  }
  return check.world ? kExitOk : kExitBadInput;
}

}  // namespace

void add_validate_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "Check a scene file and report every problem with its JSON path");
  cmd->add_option("scene", opt->scene, "Scene file")->required();
  cmd->add_flag("--json", opt->json,
                "Print one JSON object on standard output: valid, errors (each with its JSON pointer), warnings");
  cmd->callback([opt, &exit_code] { exit_code = validate(*opt); });
}

}  // namespace oba::cli
