// oba view DIR [--port P]: serves an output folder of `oba run` and the web
// viewer on http://127.0.0.1:P/ until Ctrl-C.
// oba render DIR --frame K --out FILE.png [--width W --height H] [--static MODE | --see-through]:
// a still of frame K drawn by the same viewer in headless Chromium.
//
// Both run a Node.js script of viewer/ (serve.mjs, render.mjs; docs/viewer.md):
// the viewer is a web page, and the browser automation that draws it without a
// display (playwright-core) is a Node library, so a C++ server would only
// duplicate half of it. The scripts are found in OBA_VIEWER_DIR when that is
// set in the environment, else in the viewer/ folder of the source tree this
// executable was built from (the compile definition OBA_SOURCE_DIR).
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"

extern char** environ;

namespace oba::cli {
namespace {

namespace fs = std::filesystem;

// The viewer folder, or empty after saying why there is none. The page needs
// three and uplot; drawing it headless needs playwright-core as well.
fs::path viewer_dir(bool headless) {
  fs::path dir;
  if (const char* env = std::getenv("OBA_VIEWER_DIR"); env != nullptr && *env != '\0') {
    dir = env;
  } else {
#ifdef OBA_SOURCE_DIR
    dir = fs::path(OBA_SOURCE_DIR) / "viewer";
#else
    std::fprintf(stderr, "oba: this executable does not know where the viewer is; set OBA_VIEWER_DIR to the viewer/ folder\n");
    return {};
#endif
  }
  std::error_code ec;
  if (!fs::is_regular_file(dir / "serve.mjs", ec)) {
    std::fprintf(stderr, "oba: no viewer in %s (serve.mjs is missing); set OBA_VIEWER_DIR to the viewer/ folder\n",
                 dir.c_str());
    return {};
  }
  std::vector<const char*> packages = {"three", "uplot"};
  if (headless) packages.push_back("playwright-core");
  for (const char* package : packages) {
    if (!fs::is_directory(dir / "node_modules" / package, ec)) {
      std::fprintf(stderr, "oba: the viewer's npm packages are not installed (no node_modules/%s): run `npm ci` in %s "
                   "(scripts/setup.sh does)\n", package, dir.c_str());
      return {};
    }
  }
  return dir;
}

bool is_output_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    std::fprintf(stderr, "oba: %s is not a folder (give the --out folder of `oba run`)\n", dir.c_str());
    return false;
  }
  return true;
}

// Runs `node script args...` in the foreground and maps its exit status to
// ours. Ctrl-C reaches node through the terminal's process group; this process
// ignores it meanwhile so that node decides how the job ends.
int run_node(const fs::path& script, const std::vector<std::string>& args, int on_interrupt) {
  std::vector<std::string> words = {"node", script.string()};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);

  // The child must not inherit the ignored SIGINT: exec keeps ignored signals.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);

  struct sigaction ignore = {};
  ignore.sa_handler = SIG_IGN;
  struct sigaction previous = {};
  sigaction(SIGINT, &ignore, &previous);

  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "node", nullptr, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  int status = 0;
  if (spawned == 0) {
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  sigaction(SIGINT, &previous, nullptr);

  if (spawned != 0) {
    std::fprintf(stderr, "oba: cannot start node (Node.js 20, which runs the viewer): %s\n", std::strerror(spawned));
    return kExitFailure;
  }
  if (WIFSIGNALED(status)) return WTERMSIG(status) == SIGINT ? on_interrupt : kExitFailure;
  // The scripts exit with the codes of commands.h.
  switch (WEXITSTATUS(status)) {
    case 0: return kExitOk;
    case 2: return kExitUsage;
    case 3: return kExitBadInput;
    default: return kExitFailure;
  }
}

struct ViewOptions {
  std::string dir;
  int port = 8765;
};

int view(const ViewOptions& opt) {
  if (!is_output_folder(opt.dir)) return kExitBadInput;
  const fs::path viewer = viewer_dir(false);
  if (viewer.empty()) return kExitFailure;
  // Ctrl-C is how a viewing session ends: not a failure.
  return run_node(viewer / "serve.mjs", {"--dir", opt.dir, "--port", std::to_string(opt.port)}, kExitOk);
}

struct RenderOptions {
  std::string dir;
  int frame = 0;
  std::string out;
  int width = 1280;
  int height = 720;
  std::string static_mode = "auto";
  bool see_through = false;
};

int render(const RenderOptions& opt) {
  if (!is_output_folder(opt.dir)) return kExitBadInput;
  const fs::path viewer = viewer_dir(true);
  if (viewer.empty()) return kExitFailure;
  std::vector<std::string> args = {"--dir",   opt.dir,   "--frame", std::to_string(opt.frame),
                                   "--out",   opt.out,   "--width", std::to_string(opt.width),
                                   "--height", std::to_string(opt.height),
                                   "--static", opt.see_through ? std::string("see-through") : opt.static_mode};
  return run_node(viewer / "render.mjs", args, kExitInterrupted);
}

}  // namespace

void add_view_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand("view", "Serve an output folder and the web viewer on localhost (docs/viewer.md)");
  cmd->add_option("dir", opt->dir, "Output folder of `oba run` (animation.glb, stats.csv, contacts.csv)")->required();
  cmd->add_option("--port", opt->port, "Port on 127.0.0.1 (0: any free port)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->callback([opt, &exit_code] { exit_code = view(*opt); });
}

void add_render_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render one frame of an output folder to a PNG, without a display");
  cmd->add_option("dir", opt->dir, "Output folder of `oba run`")->required();
  cmd->add_option("--frame", opt->frame, "Scene frame to draw (0 is the initial state)")
      ->required()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", opt->out, "PNG file to write")->required();
  cmd->add_option("--width", opt->width, "Image width in pixels")->capture_default_str()->check(CLI::Range(16, 8192));
  cmd->add_option("--height", opt->height, "Image height in pixels")->capture_default_str()->check(CLI::Range(16, 8192));
  CLI::Option* mode =
      cmd->add_option("--static", opt->static_mode,
                      "How static bodies (floors, walls) are drawn: auto (faintly where they hide a moving body), "
                      "see-through (all faintly), opaque, hidden")
          ->capture_default_str()
          ->check(CLI::IsMember({"auto", "see-through", "opaque", "hidden"}));
  cmd->add_flag("--see-through", opt->see_through, "The same as --static see-through")->excludes(mode);
  cmd->callback([opt, &exit_code] { exit_code = render(*opt); });
}

}  // namespace oba::cli
