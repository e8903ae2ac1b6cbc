// Free flight for many bodies: the frame loop's cost with no contacts at all,
// which must stay negligible beside the QP stages. Reports µs per body per frame.
#include <benchmark/benchmark.h>

#include <random>

#include "oba/sim/frame_loop.h"

namespace oba {
namespace {

World flying_bodies(int count, bool tumbling) {
  World w;
  w.materials.push_back(Material{});
  w.shapes.push_back(
      Shape::build({ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 1.0, 1.5)))}).value());
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < count; ++i) {
    Body b;
    b.shape = 0;
    b.material = 0;
    b.x = Vec3(i % 100, (i / 100) % 100, i / 10000) * 4.0;
    w.assign_mass(b);
    b.p = b.mass * Vec3(u(rng), u(rng), 5.0 + u(rng));
    if (tumbling) b.l = b.inertia_world() * Vec3(u(rng), 3.0 * u(rng), u(rng));
    w.bodies.push_back(b);
  }
  return w;
}

void BM_FreeFlightFrame(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  World w = flying_bodies(count, state.range(1) != 0);
  FrameLoop sim(w);
  for (auto _ : state) {
    FrameStats s = sim.step();
    benchmark::DoNotOptimize(s);
  }
  // items/s are bodies advanced per second: 1e6 / items_per_second is µs per body.
  state.SetItemsProcessed(state.iterations() * count);
}
BENCHMARK(BM_FreeFlightFrame)->ArgsProduct({{10000}, {0, 1}})->ArgNames({"bodies", "tumbling"})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace oba
