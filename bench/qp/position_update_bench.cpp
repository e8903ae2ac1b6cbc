// Solve time of synthetic position-update QPs (tests/qp/synthetic_position_update.h)
// at the sizes of the paper's scenes (Table 2): cubejam, 100 cubes with about
// 170 close pairs (4 critical vertices per body and pair), and hourglass,
// 1000 spheres with about 1700 close pairs (1 critical vertex per body and
// pair); then the growth of solve time with the number of constraints m.
//
// Each benchmark re-solves the same problem; the oba solver object and the
// Result are kept, as the simulation keeps them, so its symbolic analysis is
// re-used after the first iteration and the Result's storage throughout. Counters: m (rows), iterations per solve. Last, the cost of
// running a backend in a child process (qp/isolated_solver.h), as the
// stages' Clp fallback does.
#include "oba/qp/clp_solver.h"
#include "oba/qp/interior_point_solver.h"
#include "oba/qp/isolated_solver.h"

#include "synthetic_position_update.h"

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

namespace {

using oba::qp::testing::SyntheticOptions;

SyntheticOptions scene(int bodies, int pairs, int vertices) {
  SyntheticOptions o;
  o.bodies = bodies;
  o.pairs = pairs;
  o.vertices_per_side = vertices;
  o.seed = 7;
  return o;
}

void solve_with(benchmark::State& state, oba::qp::Solver& solver, const SyntheticOptions& options) {
  const oba::qp::Problem problem = oba::qp::testing::make_position_update_qp(options).problem;
  int iterations = 0;
  bool optimal = true;
  oba::qp::Result r;
  for (auto _ : state) {
    solver.solve(problem, r);
    iterations = r.iterations;
    optimal = optimal && r.status == oba::qp::Status::Optimal;
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["m"] = problem.num_constraints();
  state.counters["n"] = problem.num_variables();
  state.counters["iterations"] = iterations;
  state.counters["optimal"] = optimal ? 1 : 0;
}

template <class SolverType>
void solve(benchmark::State& state, const SyntheticOptions& options) {
  SolverType solver;
  solve_with(state, solver, options);
}

void BM_Cubejam_Oba(benchmark::State& s) { solve<oba::qp::InteriorPointSolver>(s, scene(100, 170, 4)); }
void BM_Cubejam_Clp(benchmark::State& s) { solve<oba::qp::ClpSolver>(s, scene(100, 170, 4)); }
void BM_Hourglass_Oba(benchmark::State& s) { solve<oba::qp::InteriorPointSolver>(s, scene(1000, 1700, 1)); }
void BM_Hourglass_Clp(benchmark::State& s) { solve<oba::qp::ClpSolver>(s, scene(1000, 1700, 1)); }

// Growth with m: cube-like pairs (8 rows each), about 1.7 pairs per body.
void BM_Growth_Oba(benchmark::State& s) {
  const int pairs = static_cast<int>(s.range(0));
  solve<oba::qp::InteriorPointSolver>(s, scene(pairs * 10 / 17, pairs, 4));
}
void BM_Growth_Clp(benchmark::State& s) {
  const int pairs = static_cast<int>(s.range(0));
  solve<oba::qp::ClpSolver>(s, scene(pairs * 10 / 17, pairs, 4));
}

// The child process's cost: the same backend in-process and isolated, with
// `range(0)` MB of the caller's memory written first (a fork copies the
// page tables, and the pages the caller writes while the child lives).
// Wall-clock time: the child's processor time is not the caller's.
void isolation(benchmark::State& s, bool isolated) {
  std::vector<char> ballast(static_cast<size_t>(s.range(0)) << 20, 1);
  benchmark::DoNotOptimize(ballast.data());
  std::unique_ptr<oba::qp::Solver> solver = std::make_unique<oba::qp::InteriorPointSolver>();
  if (isolated) solver = std::make_unique<oba::qp::IsolatedSolver>(std::move(solver), 60.0);
  solve_with(s, *solver, scene(10, 20, 4));
}
void BM_Small_Oba(benchmark::State& s) { isolation(s, false); }
void BM_Small_IsolatedOba(benchmark::State& s) { isolation(s, true); }
void BM_Cubejam_IsolatedClp(benchmark::State& s) {
  oba::qp::IsolatedSolver solver(std::make_unique<oba::qp::ClpSolver>(), 60.0);
  solve_with(s, solver, scene(100, 170, 4));
}

BENCHMARK(BM_Cubejam_Oba)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cubejam_Clp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hourglass_Oba)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hourglass_Clp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Growth_Oba)->RangeMultiplier(2)->Range(50, 3200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Growth_Clp)->RangeMultiplier(2)->Range(50, 3200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Small_Oba)->Arg(0)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Small_IsolatedOba)->Arg(0)->Arg(64)->Arg(512)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cubejam_IsolatedClp)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
