// oba view DIR [--port P]: serves an output folder of `oba run` and the web
// viewer on http://127.0.0.1:P/ until Ctrl-C.
// oba render DIR --frame K --out FILE.png [--width W --height H] [--static MODE | --see-through]:
// a still of frame K drawn by the same viewer in headless Chromium.
//
// Both run a Node.js script of viewer/ (serve.mjs, render.mjs; docs/viewer.md):
// the viewer is a web page, and the browser automation that draws it without a
// display (playwright-core) is a Node library, so a C++ server would only
// duplicate half of it. The scripts are found in OBA_VIEWER_DIR when that is
// set in the environment, else in the viewer/ folder of the installation or
// the source tree (data_dir.h).
//
// Every way of stopping oba stops node: SIGINT, SIGTERM and SIGHUP are passed
// on to it (a terminal's Ctrl-C reaches both anyway), and node's standard
// input is a pipe that only oba holds open, so that even a killed oba
// (SIGKILL) closes it, which serve.mjs --until-stdin-closes takes as its cue
// to stop.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "data_dir.h"
#include "option_checks.h"

extern char** environ;

namespace oba::cli {
namespace {

namespace fs = std::filesystem;

// Where the viewer's files are looked for.
fs::path viewer_location() {
  if (const char* env = std::getenv("OBA_VIEWER_DIR"); env != nullptr && *env != '\0') return env;
  return data_dir("viewer");
}

// The viewer folder, or empty after saying why there is none. The page needs
// three and uplot; drawing it headless needs playwright-core as well.
fs::path viewer_dir(bool headless) {
  const fs::path dir = viewer_location();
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

// The signals that stop oba, passed on to node while it runs.
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

volatile std::sig_atomic_t g_node_pid = 0;     // 0: node is not running
volatile std::sig_atomic_t g_stop_signal = 0;  // the last stop signal received

extern "C" void pass_on_to_node(int signal) {
  g_stop_signal = signal;
  if (g_node_pid > 0) kill(static_cast<pid_t>(g_node_pid), signal);
}

// Runs `node script args...` and maps its exit status to ours; a stop signal
// ends the job with `on_stop`. Node's standard input is the read end of a
// pipe whose write end closes with this process, however it ends.
int run_node(const fs::path& script, const std::vector<std::string>& args, int on_stop) {
  std::vector<std::string> words = {"node", script.string()};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);

  int lifeline[2];
  if (pipe2(lifeline, O_CLOEXEC) != 0) {
    std::fprintf(stderr, "oba: cannot make a pipe for node: %s\n", std::strerror(errno));
    return kExitFailure;
  }
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_adddup2(&files, lifeline[0], STDIN_FILENO);

  // The stop signals are blocked from before node starts until its pid is
  // known, so that none is lost in between; node starts with them unblocked
  // and at their defaults.
  sigset_t stops;
  sigemptyset(&stops);
  for (int sig : kStopSignals) sigaddset(&stops, sig);
  sigset_t previous_mask;
  sigprocmask(SIG_BLOCK, &stops, &previous_mask);
  struct sigaction pass_on = {};
  pass_on.sa_handler = pass_on_to_node;
  sigemptyset(&pass_on.sa_mask);
  struct sigaction previous[std::size(kStopSignals)];
  for (size_t i = 0; i < std::size(kStopSignals); ++i) sigaction(kStopSignals[i], &pass_on, &previous[i]);
  g_stop_signal = 0;

  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setsigdefault(&attr, &stops);
  posix_spawnattr_setsigmask(&attr, &previous_mask);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "node", &files, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&files);
  close(lifeline[0]);
  if (spawned == 0) g_node_pid = pid;
  sigprocmask(SIG_SETMASK, &previous_mask, nullptr);

  int status = 0;
  if (spawned == 0) {
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  g_node_pid = 0;
  for (size_t i = 0; i < std::size(kStopSignals); ++i) sigaction(kStopSignals[i], &previous[i], nullptr);
  close(lifeline[1]);

  if (spawned != 0) {
    std::fprintf(stderr, "oba: cannot start node (Node.js 20, which runs the viewer): %s\n", std::strerror(spawned));
    return kExitFailure;
  }
  if (g_stop_signal != 0 || (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT)) return on_stop;
  if (WIFSIGNALED(status)) return kExitFailure;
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
  // Ctrl-C (or any stop signal) is how a viewing session ends: not a failure.
  return run_node(viewer / "serve.mjs",
                  {"--dir", opt.dir, "--port", std::to_string(opt.port), "--until-stdin-closes"}, kExitOk);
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
  cmd->footer([] { return "Viewer files: " + viewer_location().string() + " (OBA_VIEWER_DIR overrides)"; });
  cmd->add_option("dir", opt->dir, "Output folder of `oba run` (animation.glb, stats.csv, contacts.csv)")->required();
  cmd->add_option("--port", opt->port, "Port on 127.0.0.1 (0: any free port)")
      ->capture_default_str()
      ->check(whole_number(0, 65535));
  cmd->callback([opt, &exit_code] { exit_code = view(*opt); });
}

void add_render_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render one frame of an output folder to a PNG, without a display");
  cmd->add_option("dir", opt->dir, "Output folder of `oba run`")->required();
  cmd->add_option("--frame", opt->frame, "Scene frame to draw (0 is the initial state)")
      ->required()
      ->check(whole_number());
  cmd->add_option("--out", opt->out, "PNG file to write")->required();
  cmd->add_option("--width", opt->width, "Image width in pixels")->capture_default_str()->check(whole_number(16, 8192));
  cmd->add_option("--height", opt->height, "Image height in pixels")->capture_default_str()->check(whole_number(16, 8192));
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
