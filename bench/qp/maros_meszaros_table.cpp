// Solves the Maros-Meszaros set with one or both backends and prints a table:
// per problem the status, objective error against the manifest's reference,
// residuals, iterations and time; then per backend the success count and the
// shifted geometric mean of solve time (shift 10 ms, failures charged the time
// limit), as the qpbenchmark project reports them.
//
//   maros_meszaros_table [--backend oba|clp|both] [--max-n N] [--time-limit S] [--only NAME]... [--verbose 1]
//
// Success means: status Optimal, relative primal residual ≤ 1e-9, relative
// gap ≤ 1e-9 and |obj − ref| ≤ 1e-6·max(1, |ref|) (see docs/qp.md).
#include "oba/qp/clp_solver.h"
#include "oba/qp/interior_point_solver.h"
#include "oba/qp/qps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Entry {
  std::string name;
  int n = 0;
  double reference = NAN;
};

std::vector<Entry> read_manifest(const std::string& dir) {
  std::ifstream in(dir + "/manifest.csv");
  std::vector<Entry> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string field;
    while (std::getline(s, field, ',')) fields.push_back(field);
    if (fields.size() < 6) continue;
    Entry e;
    e.name = fields[0];
    e.n = std::stoi(fields[1]);
    if (!fields[5].empty()) e.reference = std::stod(fields[5]);
    out.push_back(e);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string backend = "both";
  int max_n = 1 << 30;
  double time_limit = 60.0;
  std::vector<std::string> only;
  bool verbose = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--backend") backend = argv[i + 1];
    else if (flag == "--max-n") max_n = std::atoi(argv[i + 1]);
    else if (flag == "--time-limit") time_limit = std::atof(argv[i + 1]);
    else if (flag == "--only") only.emplace_back(argv[i + 1]);
    else if (flag == "--verbose") verbose = std::atoi(argv[i + 1]) != 0;
    else {
      std::fprintf(stderr, "unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  const std::string dir = std::string(OBA_SHARED_DIR) + "/qp/maros-meszaros";
  const std::vector<Entry> entries = read_manifest(dir);
  if (entries.empty()) {
    std::fprintf(stderr, "no manifest in %s\n", dir.c_str());
    return 1;
  }
  std::vector<std::string> backends;
  if (backend == "both" || backend == "oba") backends.emplace_back("oba");
  if (backend == "both" || backend == "clp") backends.emplace_back("clp");

  std::map<std::string, int> solved, tried;
  std::map<std::string, double> log_sum;
  constexpr double kShift = 0.01;
  std::printf("%-10s %6s %-4s %-18s %10s %9s %9s %9s %5s %9s\n", "problem", "n", "be", "status", "obj_err",
              "pres", "dres", "gap", "iter", "seconds");
  for (const Entry& e : entries) {
    if (e.n > max_n) continue;
    if (!only.empty() && std::find(only.begin(), only.end(), e.name) == only.end()) continue;
    oba::qp::Problem problem;
    try {
      problem = oba::qp::read_qps_file(dir + "/" + e.name + ".qps");
    } catch (const std::exception& ex) {
      std::printf("%-10s read error: %s\n", e.name.c_str(), ex.what());
      continue;
    }
    for (const std::string& b : backends) {
      oba::qp::Settings settings;
      settings.time_limit_seconds = time_limit;
      settings.verbose = verbose;
      auto solver = oba::qp::make_solver(oba::qp::parse_backend(b), settings);
      const oba::qp::Result r = solver->solve(problem);
      const double err = std::isnan(e.reference) ? NAN
                                                  : std::abs(r.objective - e.reference) / std::max(1.0, std::abs(e.reference));
      const bool ok = r.status == oba::qp::Status::Optimal && r.residuals.primal_relative <= 1e-9 &&
                      r.residuals.gap_relative <= 1e-9 && !(err > 1e-6);
      ++tried[b];
      solved[b] += ok;
      log_sum[b] += std::log((ok ? r.seconds : time_limit) + kShift);
      std::printf("%-10s %6d %-4s %-18s %10.2e %9.1e %9.1e %9.1e %5d %9.4f%s\n", e.name.c_str(), e.n, b.c_str(),
                  std::string(oba::qp::to_string(r.status)).c_str(), err, r.residuals.primal_relative,
                  r.residuals.dual_relative, r.residuals.gap_relative, r.iterations, r.seconds, ok ? "" : "  FAIL");
      std::fflush(stdout);
    }
  }
  for (const std::string& b : backends)
    std::printf("backend %s: solved %d / %d, shifted geometric mean time %.4f s (shift %.2f s)\n", b.c_str(), solved[b],
                tried[b], std::exp(log_sum[b] / std::max(1, tried[b])) - kShift, kShift);
  return 0;
}
