// oba's interior-point solver on the Maros-Meszaros convex QP set, found under
// OBA_SHARED_DIR/qp/maros-meszaros (see its README). A problem is solved when
// the status is Optimal, the relative primal residual and relative gap are at
// most 1e-9 and the objective is within 1e-6·max(1, |ref|) of the manifest's
// reference (the max(1, ·) is the absolute tolerance the README asks for on
// problems whose optimum is 0).
//
// Built twice: the default test runs the problems with fewer than 1000
// variables under a time cap per problem; OBA_MM_ALL (the `long` test) runs the
// whole set. Both require 90 % of the small problems.
#include "oba/qp/interior_point_solver.h"
#include "oba/qp/qps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef OBA_MM_ALL
#define OBA_MM_ALL 0
#endif
// Distinct test names for the two builds, so that CTest lists both.
#if OBA_MM_ALL
#define OBA_MM_TEST WholeSet
#else
#define OBA_MM_TEST ProblemsWithFewerThan1000Variables
#endif

namespace oba::qp {
namespace {

struct Reference {
  std::string name;
  int n = 0;
  double objective = NAN;
};

std::vector<Reference> manifest(const std::string& dir) {
  std::vector<Reference> out;
  std::ifstream in(dir + "/manifest.csv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<std::string> f;
    std::string field;
    while (std::getline(s, field, ',')) f.push_back(field);
    if (f.size() < 6 || f[5].empty()) continue;  // no reference value
    out.push_back({f[0], std::stoi(f[1]), std::stod(f[5])});
  }
  return out;
}

TEST(MarosMeszaros, OBA_MM_TEST) {
  const std::string dir = std::string(OBA_SHARED_DIR) + "/qp/maros-meszaros";
  if (!std::filesystem::exists(dir + "/manifest.csv"))
    GTEST_SKIP() << "Maros-Meszaros set not found in " << dir << " (set the CMake cache variable OBA_SHARED_DIR)";
  const std::vector<Reference> problems = manifest(dir);
  ASSERT_FALSE(problems.empty());

  int small_total = 0, small_solved = 0, total = 0, solved = 0;
  InteriorPointSolver solver;
  solver.settings.time_limit_seconds = OBA_MM_ALL ? 600.0 : 10.0;
  for (const Reference& ref : problems) {
    const bool small = ref.n < 1000;
    if (!OBA_MM_ALL && !small) continue;
    const Problem p = read_qps_file(dir + "/" + ref.name + ".qps");
    const Result r = solver.solve(p);
    const double error = std::abs(r.objective - ref.objective) / std::max(1.0, std::abs(ref.objective));
    const bool ok = r.status == Status::Optimal && r.residuals.primal_relative <= 1e-9 &&
                    r.residuals.gap_relative <= 1e-9 && error <= 1e-6;
    if (!ok)
      std::printf("  not solved: %-10s %-18s objective error %.1e, primal %.1e, gap %.1e, %d iterations, %.2f s\n",
                  ref.name.c_str(), std::string(to_string(r.status)).c_str(), error, r.residuals.primal_relative,
                  r.residuals.gap_relative, r.iterations, r.seconds);
    ++total;
    solved += ok;
    if (small) {
      ++small_total;
      small_solved += ok;
    }
  }
  std::printf("Maros-Meszaros: %d / %d problems with n < 1000 solved; %d / %d over the problems run\n", small_solved,
              small_total, solved, total);
  EXPECT_GE(small_solved, 0.9 * small_total);
}

}  // namespace
}  // namespace oba::qp
