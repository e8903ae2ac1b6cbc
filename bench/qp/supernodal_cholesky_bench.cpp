// The numeric factorisation of position-update normal equations
// N = P + I + AᵀWA (qp/normal_equations.h) on synthetic piles of cubes on a
// cubic grid (tests/qp/synthetic_position_update.h), in AMD order: CHOLMOD's
// simplicial LLᵀ, the library reference, and oba's simplicial LDLᵀ
// (qp/simplicial_ldlt.h, which the normal equations use below the switch),
// against oba's supernodal LLᵀ (qp/supernodal_cholesky.h), each on its
// symbolic analysis kept across iterations, as the interior-point method
// keeps it. Counters: n, the
// entries of the supernodal factor, and CHOLMOD's flops per entry of L,
// the figure NormalEquations chooses between the two by (40 and above:
// supernodal).
#include "oba/qp/supernodal_cholesky.h"

#include "synthetic_position_update.h"

#include "oba/qp/cholmod_view.h"
#include "oba/qp/simplicial_ldlt.h"

#include <benchmark/benchmark.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

namespace {

using oba::qp::upper_triangle_view;
using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// The upper triangle of the pile's normal equations, AMD-permuted.
Sparse pile_normal_equations(int bodies) {
  oba::qp::testing::SyntheticOptions o;
  o.bodies = bodies;
  o.pairs = 3 * bodies;  // the grid's neighbours
  o.vertices_per_side = 4;
  o.seed = 7;
  const oba::qp::Problem problem = oba::qp::testing::make_position_update_qp(o).problem;
  const Sparse& a = problem.A;
  Sparse identity(a.cols(), a.cols());
  identity.setIdentity();
  Sparse full = Sparse(problem.P.selfadjointView<Eigen::Upper>()) + Sparse(a.transpose() * a) + identity;
  Eigen::AMDOrdering<int> amd;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  amd(full, order);
  Sparse permuted;
  permuted.resize(full.rows(), full.cols());
  permuted.selfadjointView<Eigen::Upper>() = full.selfadjointView<Eigen::Upper>().twistedBy(order.inverse());
  permuted.makeCompressed();
  return permuted;
}

struct Common {
  Common() {
    cholmod_start(&c);
    c.print = 0;
    c.supernodal = CHOLMOD_SIMPLICIAL;
    c.final_ll = 1;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    c.postorder = 0;
  }
  ~Common() { cholmod_finish(&c); }
  cholmod_common c;
};

void BM_CholmodSimplicial(benchmark::State& state) {
  Sparse m = pile_normal_equations(static_cast<int>(state.range(0)));
  cholmod_sparse a = upper_triangle_view(m);
  Common common;
  cholmod_factor* factor = cholmod_analyze(&a, &common.c);
  const auto* counts = static_cast<const int*>(factor->ColCount);
  double entries = 0.0, flops = 0.0;
  for (int j = 0; j < static_cast<int>(m.rows()); ++j) {
    entries += counts[j];
    flops += static_cast<double>(counts[j]) * counts[j];
  }
  for (auto _ : state) {
    cholmod_factorize(&a, factor, &common.c);
    benchmark::DoNotOptimize(factor->x);
  }
  state.counters["n"] = static_cast<double>(m.rows());
  state.counters["flops_per_entry"] = flops / entries;
  cholmod_free_factor(&factor, &common.c);
}

void BM_SimplicialLdlt(benchmark::State& state) {
  const Sparse m = pile_normal_equations(static_cast<int>(state.range(0)));
  const oba::qp::SparseView view(m.rows(), m.cols(), m.nonZeros(), m.outerIndexPtr(), m.innerIndexPtr(),
                                 m.valuePtr());
  oba::qp::SimplicialLdlt factor;
  factor.analyse(view);
  bool ok = true;
  for (auto _ : state) {
    ok = factor.factorize(view, /*positive_definite=*/true) && ok;
    benchmark::DoNotOptimize(ok);
  }
  state.counters["n"] = static_cast<double>(m.rows());
  if (!ok) state.SkipWithError("not positive definite");
}

void BM_Supernodal(benchmark::State& state) {
  Sparse m = pile_normal_equations(static_cast<int>(state.range(0)));
  cholmod_sparse a = upper_triangle_view(m);
  Common common;
  oba::qp::SupernodalCholesky factor;
  factor.analyse(&a, &common.c);
  bool ok = true;
  for (auto _ : state) {
    ok = factor.factorize(&a) && ok;
    benchmark::DoNotOptimize(ok);
  }
  state.counters["n"] = static_cast<double>(m.rows());
  state.counters["factor_entries"] = static_cast<double>(factor.factor_entries());
  if (!ok) state.SkipWithError("not positive definite");
}

// 8 cubes (2 × 2 × 2) to 1000 (10 × 10 × 10).
BENCHMARK(BM_CholmodSimplicial)->Arg(8)->Arg(27)->Arg(125)->Arg(343)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimplicialLdlt)->Arg(8)->Arg(27)->Arg(125)->Arg(343)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Supernodal)->Arg(8)->Arg(27)->Arg(125)->Arg(343)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
