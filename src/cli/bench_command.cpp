// oba bench SCENES... | --all: runs scenes and prints the columns of the
// paper's Table 2 (Milenkovic & Schmidl 2001, section 4) beside the paper's
// own figures, as Markdown on standard output and as bench.md and bench.csv
// in the output folder. --all runs the eight scenes of Table 2 from the
// bundled scenes/ folder; as that takes hours, it must be asked for, and
// the estimate is printed first. The columns are documented in
// docs/results.md.
//
// Two options serve the efficiency experiment of section 4 (Figure 9):
// --release EVERY:COUNT holds the scene's dynamic bodies back and drops them
// COUNT at a time every EVERY frames ("200 cubes in packages of nine at every
// ten frames"), and --qp-log FILE records every QP the stages solve
// (sim/qp_log.h) as CSV.
//
// `pile` is no file: it is the pile-1000 recipe at --cubes N cubes
// (pile_scene.h), its row named pile-N, so that a pile's cost can be
// measured against its size; --write-scene also writes it as a scene file.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "data_dir.h"
#include "interrupt.h"
#include "oba/api/scene_impl.h"
#include "oba/io/atomic_file.h"
#include "oba/sim/qp_log.h"
#include "oba/sim/frame_loop.h"
#include "oba/util/result.h"
#include "option_checks.h"
#include "pile_scene.h"
#include "progress.h"
#include "scene_file.h"

namespace oba::cli {
namespace {

// One row of Table 2 as the paper printed it.
struct PaperRow {
  const char* scene;
  const char* solids;
  double close_pairs, collisions, contacts;
  int frames;
  double seconds, qps, rollbacks_percent;
};

constexpr PaperRow kTable2[] = {
    {"stack", "10", 6.6, 29, 25.7, 600, 0.9, 3, 0},
    {"cubejam", "100", 172, 411.7, 278.4, 1500, 22.2, 4.8, 0},
    {"wall", "90", 129.2, 404.3, 220.6, 600, 12.3, 4, 0},
    {"jacks", "50(150)", 123.3, 167.1, 94, 1500, 15.5, 4.6, 0.03},
    {"pendulum", "6", 0, 0, 0, 1000, 0.1, 2.1, 0},
    {"hybrid", "100", 159.1, 518.7, 497.6, 1500, 25.9, 4.8, 0.07},
    {"hourglass", "1000", 1723.4, 1673.6, 1673.6, 2000, 13.5, 2.6, 0},
    {"robot", "306", 308, 507.7, 507.7, 580, 75.5, 6, 2.7}};

// Processor milliseconds a frame of each scene of Table 2 took in the table
// of docs/results.md (the project's 2-core build machine, December 2026),
// for the estimate said before a run: `oba bench --all` takes hours.
struct ReferenceSpeed {
  const char* scene;
  double cpu_ms_per_frame;
};

constexpr ReferenceSpeed kReferenceSpeed[] = {{"stack", 11.5},       {"cubejam", 171.2},  {"wall", 103.4},
                                              {"jacks", 65.1},        {"pendulum", 0.9},   {"hybrid", 98.6},
                                              {"hourglass", 12802.4}, {"robot", 4207.3}};

const PaperRow* paper_row(const std::string& name) {
  for (const PaperRow& r : kTable2)
    if (name == r.scene) return &r;
  return nullptr;
}

// Seconds the first `frames` frames of bundled scene `name` take at the
// reference speed; nothing for another scene.
std::optional<double> estimated_seconds(const std::string& name, int frames) {
  for (const ReferenceSpeed& r : kReferenceSpeed)
    if (name == r.scene) return frames * r.cpu_ms_per_frame / 1000.0;
  return std::nullopt;
}

// "40 s", "12 min", "8.2 h".
std::string duration_text(double seconds) {
  char buf[32];
  if (seconds < 90) {
    std::snprintf(buf, sizeof buf, "%.0f s", seconds);
  } else if (seconds < 5400) {
    std::snprintf(buf, sizeof buf, "%.0f min", seconds / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f h", seconds / 3600);
  }
  return buf;
}

// Our measurement of one scene: per-frame means of the FrameStats columns.
struct Measured {
  std::string scene;
  int solids = 0;  // dynamic and animated bodies
  int parts = 0;   // their convex parts
  int frames = 0;
  double close_pairs = 0, collisions = 0, contacts = 0, seconds = 0, qps = 0, rollbacks = 0;
  double position_seconds = 0, momentum_seconds = 0, acceleration_seconds = 0;
  double rd_seconds = 0;  // the hybrid's retroactive detection (section 3.5)
  // Processor time of the whole run per frame (std::clock), which other
  // processes sharing the machine do not inflate as they do the wall clock.
  double cpu_seconds = 0;
  int warnings = 0;
};

struct BenchOptions {
  std::vector<std::string> scenes;
  int frames = -1;
  std::string release;  // "EVERY:COUNT", empty: every body from the start
  std::string qp_log;
  std::string out = "out/bench";
  bool all = false;  // the eight scenes of Table 2
  std::optional<int> c_max;  // overrides the scenes' solver.hybrid.c_max
  std::optional<int> threads;  // overrides the scenes' solver.threads
  std::optional<int> cubes;    // of the generated scene `pile`
  std::string write_scene;     // where to write it as a scene file, if anywhere
  bool quiet = false;
};

// The name of the generated scene (pile_scene.h).
constexpr const char* kPile = "pile";

// A bare name ("stack") is a bundled scene; anything else is a path.
std::filesystem::path scene_path(const std::string& s) {
  if (s.find('/') == std::string::npos && s.find('.') == std::string::npos)
    return data_dir("scenes") / (s + ".json");
  return s;
}

// A scene's world, and where it came from for the line said before its run.
struct BenchWorld {
  World world;
  std::string source;
};

// The generated pile, a bundled scene or a scene file.
Result<BenchWorld> bench_world(const std::string& scene, const BenchOptions& opt) {
  if (scene == kPile) {
    Result<oba::Scene> pile = pile_scene(*opt.cubes);
    if (!pile.ok()) return pile.failure();
    Result<World> world = oba::Scene::Impl::of(pile.value()).world_to_run();
    if (!world.ok()) return world.failure();
    return BenchWorld{std::move(world).value(),
                      "generated: pile-1000's recipe at " + std::to_string(*opt.cubes) + " cubes"};
  }
  const std::filesystem::path path = scene_path(scene);
  Result<World> loaded = load_command_world(path.string());
  if (!loaded.ok()) return loaded.failure();
  return BenchWorld{std::move(loaded).value(), path.string()};
}

// Packages of dynamic bodies held back from the world, in scene order.
struct Release {
  int every = 0;
  int count = 0;
  std::vector<Body> held;
  size_t next = 0;
};

// Parses "EVERY:COUNT" (both positive).
bool parse_release(const std::string& text, Release& r) {
  int every = 0, count = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d:%d%c", &every, &count, &tail) != 2 || every <= 0 || count <= 0) return false;
  r.every = every;
  r.count = count;
  return true;
}

// Moves every dynamic body out of `world` into `r.held`. Nothing may refer to
// them by index: joints are refused, and the dynamic bodies must come last.
Result<int> hold_back(World& world, Release& r) {
  if (!world.joints.empty()) return Error{"--release: the scene has joints"};
  size_t first = world.bodies.size();
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    if (world.bodies[i].is_dynamic()) first = std::min(first, i);
    else if (first < i) return Error{"--release: the dynamic bodies must come after the others in the scene"};
  }
  r.held.assign(world.bodies.begin() + static_cast<std::ptrdiff_t>(first), world.bodies.end());
  world.bodies.resize(first);
  return static_cast<int>(r.held.size());
}

// Drops the next package when its frame has come: its bodies keep their
// places across the shaft and their poses, lifted or lowered together so that
// the package's lowest point is 1 m above the highest dynamic body ("from a
// small height"). The caches are dropped because bodies were added.
void release_due(World& world, FrameLoop& sim, Release& r) {
  if (r.next >= r.held.size() || world.frame % r.every != 0) return;
  double top = 0.0;
  for (const Body& b : world.bodies) {
    if (b.is_dynamic()) top = std::max(top, b.x.z() + world.shape_of(b).radius());
  }
  const size_t end = std::min(r.held.size(), r.next + static_cast<size_t>(r.count));
  double bottom = r.held[r.next].x.z();
  for (size_t i = r.next; i < end; ++i) bottom = std::min(bottom, r.held[i].x.z() - world.shape_of(r.held[i]).radius());
  for (size_t i = r.next; i < end; ++i) {
    Body b = r.held[i];
    b.x.z() += top + 1.0 - bottom;
    world.bodies.push_back(b);
  }
  r.next = end;
  sim.reset_caches();
}

// Appends the log's records to `f` and empties the log, after every frame,
// so that a long experiment stopped early still leaves its QPs.
void flush_qp_log(std::FILE* f, QpLog& log) {
  static constexpr const char* kStage[] = {"position", "momentum", "acceleration"};
  for (const QpRecord& q : log.records) {
    std::fprintf(f, "%d,%s,%d,%d,%d,%d,%.9g,%s\n", q.frame, kStage[static_cast<int>(q.stage)], q.variables,
                 q.constraints, q.pairs, q.iterations, q.seconds, std::string(qp::to_string(q.status)).c_str());
  }
  std::fflush(f);
  log.records.clear();
}

Result<Measured> measure(const std::string& scene, const BenchOptions& opt) {
  const int frames_override = opt.frames;
  const bool quiet = opt.quiet;
  Result<BenchWorld> loaded = bench_world(scene, opt);
  if (!loaded.ok()) return Error{loaded.error()};
  World world = std::move(loaded.value().world);
  if (opt.c_max) world.settings.solver.hybrid_max_collisions = *opt.c_max;
  if (opt.threads) world.settings.solver.threads = *opt.threads;
  Release release;
  if (!opt.release.empty()) {
    if (!parse_release(opt.release, release)) return Error{"--release: expected EVERY:COUNT, got '" + opt.release + "'"};
    if (auto r = hold_back(world, release); !r.ok()) return Error{r.error()};
  }
  Measured m;
  m.scene = world.name.empty() ? std::filesystem::path(scene).stem().string() : world.name;
  auto count_solid = [&](const Body& b) {
    if (b.kind == BodyKind::kStatic) return;
    ++m.solids;
    m.parts += static_cast<int>(world.shape_of(b).parts().size());
  };
  for (const Body& b : world.bodies) count_solid(b);
  for (const Body& b : release.held) count_solid(b);
  const int frames = frames_override >= 0 ? frames_override : world.settings.frames;
  if (!quiet) {
    const std::optional<double> estimate = estimated_seconds(m.scene, frames);
    std::fprintf(stderr, "oba bench: %s (%s), %d frames%s\n", m.scene.c_str(), loaded.value().source.c_str(), frames,
                 estimate ? (", about " + duration_text(*estimate)).c_str() : "");
  }
  FrameLoop sim(world);
  QpLog log;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> qp_file(nullptr, &std::fclose);
  if (!opt.qp_log.empty()) {
    qp_file.reset(std::fopen(opt.qp_log.c_str(), "wb"));
    if (!qp_file) return Error{opt.qp_log + ": cannot write"};
    std::fprintf(qp_file.get(), "frame,stage,variables,constraints,pairs,iterations,seconds,status\n");
    sim.set_qp_log(&log);
  }
  const std::clock_t cpu_start = std::clock();
  Progress progress(frames, 0, quiet);
  while (m.frames < frames && !interrupt_requested()) {
    if (release.every > 0) release_due(world, sim, release);
    const FrameStats s = sim.step();
    if (qp_file) flush_qp_log(qp_file.get(), log);
    ++m.frames;
    m.close_pairs += s.close_pairs;
    m.collisions += s.collisions;
    m.contacts += s.contacts;
    m.seconds += s.seconds;
    m.qps += s.qps;
    m.rollbacks += s.rollbacks;
    m.position_seconds += s.position_seconds;
    m.momentum_seconds += s.momentum_seconds;
    m.acceleration_seconds += s.acceleration_seconds;
    m.rd_seconds += s.rd_seconds;
    m.warnings += s.warnings;
    progress.update(m.frames);
  }
  progress.finish(m.frames);
  m.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  if (m.frames > 0) {
    const double n = m.frames;
    for (double* v : {&m.close_pairs, &m.collisions, &m.contacts, &m.seconds, &m.qps, &m.position_seconds,
                      &m.momentum_seconds, &m.acceleration_seconds, &m.rd_seconds, &m.cpu_seconds})
      *v /= n;
    m.rollbacks = 100.0 * m.rollbacks / n;  // rollbacks per 100 frames
  }
  return m;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string solids_cell(const Measured& m) {
  return m.parts == m.solids ? std::to_string(m.solids)
                             : std::to_string(m.solids) + "(" + std::to_string(m.parts) + ")";
}

// "ours (paper)" in each cell that the paper has a figure for.
std::string markdown(const std::vector<Measured>& rows) {
  std::ostringstream md;
  md << "| scene | #solids | close pairs/fr. | collisions/fr. | contacts/fr. | #frames | ms/fr. "
        "| avg. #qp/fr. | rollbacks [%] | position / momentum / acceleration / RD ms/fr. | CPU ms/fr. |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Measured& m : rows) {
    const PaperRow* p = paper_row(m.scene);
    auto cell = [&](const std::string& ours, const std::string& theirs) {
      return p ? ours + " (" + theirs + ")" : ours;
    };
    md << "| " << m.scene << " | " << cell(solids_cell(m), p ? p->solids : "")
       << " | " << cell(fmt("%.1f", m.close_pairs), p ? fmt("%.1f", p->close_pairs) : "")
       << " | " << cell(fmt("%.1f", m.collisions), p ? fmt("%.1f", p->collisions) : "")
       << " | " << cell(fmt("%.1f", m.contacts), p ? fmt("%.1f", p->contacts) : "")
       << " | " << cell(std::to_string(m.frames), p ? std::to_string(p->frames) : "")
       << " | " << cell(fmt("%.1f", 1e3 * m.seconds), p ? fmt("%.0f", 1e3 * p->seconds) : "")
       << " | " << cell(fmt("%.2f", m.qps), p ? fmt("%.1f", p->qps) : "")
       << " | " << cell(fmt("%.2f", m.rollbacks), p ? fmt("%.2f", p->rollbacks_percent) : "")
       << " | " << fmt("%.1f", 1e3 * m.position_seconds) << " / " << fmt("%.1f", 1e3 * m.momentum_seconds)
       << " / " << fmt("%.1f", 1e3 * m.acceleration_seconds) << " / " << fmt("%.1f", 1e3 * m.rd_seconds) << " | "
       << fmt("%.1f", 1e3 * m.cpu_seconds)
       << " |\n";
  }
  md << "\nEach cell: oba (the paper's Table 2: 450 MHz Pentium II, Java, CPLEX 7; hourglass 933 MHz "
        "Pentium III, C++). Rollbacks: per 100 frames.\n";
  return md.str();
}

std::string csv(const std::vector<Measured>& rows) {
  std::ostringstream c;
  c << "scene,solids,parts,close_pairs,collisions,contacts,frames,seconds,qps,rollbacks_percent,"
       "position_seconds,momentum_seconds,acceleration_seconds,rd_seconds,cpu_seconds,warnings,paper_close_pairs,paper_collisions,"
       "paper_contacts,paper_frames,paper_seconds,paper_qps,paper_rollbacks_percent\n";
  for (const Measured& m : rows) {
    c << m.scene << ',' << m.solids << ',' << m.parts << ',' << fmt("%.17g", m.close_pairs) << ','
      << fmt("%.17g", m.collisions) << ',' << fmt("%.17g", m.contacts) << ',' << m.frames << ','
      << fmt("%.17g", m.seconds) << ',' << fmt("%.17g", m.qps) << ',' << fmt("%.17g", m.rollbacks) << ','
      << fmt("%.17g", m.position_seconds) << ',' << fmt("%.17g", m.momentum_seconds) << ','
      << fmt("%.17g", m.acceleration_seconds) << ',' << fmt("%.17g", m.rd_seconds) << ','
      << fmt("%.17g", m.cpu_seconds) << ',' << m.warnings;
    if (const PaperRow* p = paper_row(m.scene)) {
      c << ',' << p->close_pairs << ',' << p->collisions << ',' << p->contacts << ',' << p->frames << ','
        << p->seconds << ',' << p->qps << ',' << p->rollbacks_percent;
    } else {
      c << ",,,,,,,";
    }
    c << '\n';
  }
  return c.str();
}

bool write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) std::fprintf(stderr, "oba bench: cannot write %s\n", path.string().c_str());
  return static_cast<bool>(f);
}

int bench(const BenchOptions& opt) {
  std::vector<std::string> scenes = opt.scenes;
  double all_seconds = 0;
  for (const PaperRow& r : kTable2) {
    if (opt.all) scenes.emplace_back(r.scene);
    all_seconds += estimated_seconds(r.scene, opt.frames >= 0 ? opt.frames : r.frames).value_or(0);
  }
  // The eight scenes take hours: never start them by accident.
  if (scenes.empty()) {
    std::string names;
    for (const PaperRow& r : kTable2) names += std::string(r.scene) + ", ";
    std::fprintf(stderr,
                 "oba bench: which scenes? Give names of bundled scenes (%sefficiency, pile-1000) or scene files,\n"
                 "or pile --cubes N for pile-1000's recipe at N cubes,\n"
                 "or --all for the eight scenes of Table 2 (about %s on a 2-core machine, docs/results.md)\n",
                 names.c_str(), duration_text(all_seconds).c_str());
    return kExitUsage;
  }
  // --cubes sizes the generated pile, which has no size without it.
  for (const std::string& s : scenes) {
    if (s == kPile && !opt.cubes) {
      std::fprintf(stderr, "oba bench: pile is generated: give its number of cubes, --cubes N\n");
      return kExitUsage;
    }
    if (s != kPile && opt.cubes) {
      std::fprintf(stderr, "oba bench: --cubes sizes the generated scene pile, not %s\n", s.c_str());
      return kExitUsage;
    }
  }
  if (!opt.write_scene.empty()) {
    const std::string text = pile_scene_file(*opt.cubes);
    if (Result<size_t> r = write_file_atomically(opt.write_scene, std::as_bytes(std::span(text.data(), text.size())));
        !r.ok()) {
      std::fprintf(stderr, "oba bench: --write-scene %s: %s\n", opt.write_scene.c_str(), r.error().c_str());
      return kExitFailure;
    }
    if (!opt.quiet) std::fprintf(stderr, "oba bench: wrote pile-%d to %s\n", *opt.cubes, opt.write_scene.c_str());
  }
  if (opt.all && !opt.quiet) {
    std::fprintf(stderr,
                 "oba bench: the eight scenes of Table 2, about %s on a 2-core machine; Ctrl-C stops and "
                 "writes the table of the frames done\n",
                 duration_text(all_seconds).c_str());
  }
  if (!opt.qp_log.empty() && scenes.size() != 1) {
    std::fprintf(stderr, "oba bench: --qp-log records one scene; give exactly one\n");
    return kExitUsage;
  }
  install_interrupt_handler();
  std::vector<Measured> rows;
  for (const std::string& s : scenes) {
    if (interrupt_requested()) break;
    Result<Measured> m = measure(s, opt);
    if (!m.ok()) {
      std::fprintf(stderr, "%s\n", m.error().c_str());
      return kExitBadInput;
    }
    rows.push_back(std::move(m).value());
  }
  const std::string md = markdown(rows);
  std::fputs(md.c_str(), stdout);
  std::error_code ec;
  std::filesystem::create_directories(opt.out, ec);
  if (ec) {
    std::fprintf(stderr, "oba bench: %s: %s\n", opt.out.c_str(), ec.message().c_str());
    return kExitFailure;
  }
  const std::filesystem::path out(opt.out);
  if (!write_text(out / "bench.md", md) || !write_text(out / "bench.csv", csv(rows))) return kExitFailure;
  if (interrupt_requested()) return kExitInterrupted;
  return kExitOk;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Run scenes and print the paper's Table 2 columns beside its figures");
  CLI::Option* scenes = cmd->add_option(
      "scenes", opt->scenes, "Scene files, or names of bundled scenes (stack, ...), or pile (generated: --cubes)");
  CLI::Option* all = cmd->add_flag("--all", opt->all,
                                   "The eight scenes of Table 2 at full length (hours: the estimate is printed first)")
                         ->excludes(scenes);
  CLI::Option* cubes =
      cmd->add_option("--cubes", opt->cubes, "The scene pile: pile-1000's recipe at N cubes, its row named pile-N")
          ->check(whole_number(1, kMaxPileCubes,
                               "a scene holds at most " + std::to_string(kMaxSceneBodies) + " bodies, the box's " +
                                   std::to_string(kPileBoxBodies) + " among them"))
          ->excludes(all);
  cmd->add_option("--write-scene", opt->write_scene,
                  "Also write the pile as this scene file, which oba run takes (with --frames 0, nothing is run)")
      ->needs(cubes);
  cmd->add_option("--frames", opt->frames, "Frames per scene (default: each scene's)")
      ->check(whole_number());
  cmd->add_option("--out", opt->out, "Folder for bench.md and bench.csv (default: out/bench)");
  cmd->add_option("--release", opt->release,
                  "EVERY:COUNT: hold the dynamic bodies back and drop COUNT of them every EVERY frames, "
                  "1 m above the highest (the efficiency experiment: 10:9)");
  cmd->add_option("--qp-log", opt->qp_log, "Write every QP solved (stage, size, pairs, iterations, seconds) to this CSV");
  cmd->add_option("--c-max", opt->c_max,
                  "Hybrid: collisions per pair of bodies and frame resolved by retroactive detection, in every "
                  "scene (0: pure OBA; overrides the scenes' solver.hybrid.c_max)")
      ->check(whole_number(0, 1000000));
  cmd->add_option("--threads", opt->threads,
                  "Threads that solve the islands of a frame (0: all cores; overrides the scenes' solver.threads)")
      ->check(whole_number(0, 1024));
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress output");
  cmd->callback([opt, &exit_code] { exit_code = bench(*opt); });
}

}  // namespace oba::cli
