// Times the interior-point method's two linear systems on dumped stage QPs
// (`oba run SCENE --dump-qp DIR`): the quasi-definite LDLᵀ of the whole KKT
// matrix (the general path) against the Cholesky of the normal equations
// (the stage QPs' path, qp/normal_equations.h). Each QP is solved and
// polished as a stage does it (sim/stage_qp.h's settings and
// solve_polished), by one solver object per path that sees the files in
// name order, so the symbolic analysis is re-used where the stage would.
//
//   stage_qp_bench [--each] DIR [DIR...]
//
// (--each: a line per QP, its iterations and CPU time on both paths.)
// Per folder and stage (from the file names, frameNNNNN-STAGE-NN.qps): the
// number of QPs, the median CPU time of a QP on each path and their ratio,
// the totals, the largest relative difference of the objectives and the
// QPs whose statuses differ.
#include "oba/qp/interior_point_solver.h"
#include "oba/qp/qps.h"
#include "oba/sim/stage_qp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 == 1 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

struct Timed {
  oba::qp::Result result;
  double seconds = 0.0;
};

Timed run(oba::qp::Solver& solver, const oba::qp::Problem& problem) {
  const double start = cpu_seconds();
  Timed t;
  oba::solve_polished(solver, problem, t.result);
  t.seconds = cpu_seconds() - start;
  return t;
}

// What one stage's QPs of a folder gave on both paths.
struct Tally {
  std::vector<double> old_times, new_times;
  double worst_objective = 0.0;
  std::string worst_file;
  int status_differs = 0;

  void print(const std::string& label) const {
    if (old_times.empty()) return;
    double old_total = 0.0, new_total = 0.0;
    for (double t : old_times) old_total += t;
    for (double t : new_times) new_total += t;
    const double old_median = median(old_times), new_median = median(new_times);
    std::printf("%s: %zu QPs\n", label.c_str(), old_times.size());
    std::printf("  median CPU ms  quasi-definite %.3f  normal equations %.3f  ratio %.2f\n", 1e3 * old_median,
                1e3 * new_median, new_median > 0.0 ? old_median / new_median : 0.0);
    std::printf("  total CPU s    quasi-definite %.3f  normal equations %.3f  ratio %.2f\n", old_total, new_total,
                new_total > 0.0 ? old_total / new_total : 0.0);
    std::printf("  largest relative objective difference %.2e (%s), statuses differing %d\n", worst_objective,
                worst_file.c_str(), status_differs);
  }
};

std::string stage_of(const std::string& file) {
  for (const char* stage : {"position", "momentum", "acceleration"})
    if (file.find(std::string("-") + stage + "-") != std::string::npos) return stage;
  return "other";
}

void bench_folder(const std::string& dir, bool each) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".qps") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());

  // One solver object per stage and path, as each stage has its own.
  std::map<std::string, std::pair<oba::qp::InteriorPointSolver, oba::qp::InteriorPointSolver>> solvers;
  std::map<std::string, Tally> tallies;
  for (const std::string& file : files) {
    const std::string stage = stage_of(file);
    auto& [general, normal] = solvers[stage];
    general.settings = oba::stage_qp_settings();
    normal.settings = oba::stage_qp_settings();
    normal.settings.linear_system = oba::qp::LinearSystem::NormalEquations;
    const oba::qp::Problem problem = oba::qp::read_qps_file(file);
    const Timed a = run(general, problem);
    const Timed b = run(normal, problem);
    if (each)
      std::printf("  %s  %d it %.2f ms | %d it %.2f ms\n", file.c_str(), a.result.iterations, 1e3 * a.seconds,
                  b.result.iterations, 1e3 * b.seconds);
    Tally& tally = tallies[stage];
    tally.old_times.push_back(a.seconds);
    tally.new_times.push_back(b.seconds);
    if (a.result.status != b.result.status) {
      ++tally.status_differs;
      std::printf("  status differs: %s  %s vs %s\n", file.c_str(), std::string(to_string(a.result.status)).c_str(),
                  std::string(to_string(b.result.status)).c_str());
      continue;
    }
    if (a.result.status != oba::qp::Status::Optimal) continue;
    const double diff =
        std::abs(a.result.objective - b.result.objective) / std::max(1.0, std::abs(a.result.objective));
    if (diff > tally.worst_objective) {
      tally.worst_objective = diff;
      tally.worst_file = file;
    }
  }
  for (const auto& [stage, tally] : tallies) tally.print(dir + " " + stage);
}

}  // namespace

int main(int argc, char** argv) {
  const bool each = argc > 1 && std::string(argv[1]) == "--each";
  if (argc < 2 + (each ? 1 : 0)) {
    std::fprintf(stderr, "usage: stage_qp_bench [--each] DIR [DIR...]\n");
    return 2;
  }
  for (int i = each ? 2 : 1; i < argc; ++i) bench_folder(argv[i], each);
  return 0;
}
