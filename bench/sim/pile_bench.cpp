// Frames of piled bodies (issues #5 and #6): cubes and spheres dropped into a
// static container, settled (not timed), then a few frames of
// FrameLoop::step timed. An iteration is one frame, so Google Benchmark's CPU
// time is the processor time per frame, which the other processes on a
// shared machine do not inflate. The counters, averaged per frame:
//
//   close_pairs, contacts, qps        Table 2's columns
//   position_qps                      QPs of the position loop (its iterations)
//   position_ms, momentum_ms,
//   acceleration_ms                   FrameStats' wall-clock stage times
//   position_share, momentum_share,
//   acceleration_share                each stage's part of the frame's wall
//                                     clock, to set beside section 4's split
//                                     (position > 50 %, the other two 20-25 %)
//   warnings                          recoveries (iteration cap, rollbacks
//                                     to the frame's start)
//
// The stage times are wall clock because FrameStats measures them so; their
// shares are comparable within a run as the load from other processes falls
// on every stage alike.
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "oba/scene/scene_loader.h"
#include "oba/sim/frame_loop.h"

namespace oba {
namespace {

// A container of inner width `inner` (floor at z = 0, walls `height` high).
World container(double inner, double height, const Material& material) {
  World w;
  w.materials.push_back(material);
  auto add_static = [&w](const Vec3& half, const Vec3& x) {
    w.shapes.push_back(Shape::build({ConvexPart::make_polyhedron(ConvexPolyhedron::box(half))}).value());
    Body b;
    b.name = "container" + std::to_string(w.bodies.size());
    b.kind = BodyKind::kStatic;
    b.shape = static_cast<int>(w.shapes.size()) - 1;
    b.material = 0;
    b.x = x;
    w.assign_mass(b);
    w.bodies.push_back(b);
  };
  const double t = 0.2;  // thickness of floor and walls
  const double h = 0.5 * inner + t;
  add_static(Vec3(h, h, 0.5 * t), Vec3(0, 0, -0.5 * t));
  add_static(Vec3(0.5 * t, h, 0.5 * height), Vec3(-h + 0.5 * t, 0, 0.5 * height));
  add_static(Vec3(0.5 * t, h, 0.5 * height), Vec3(h - 0.5 * t, 0, 0.5 * height));
  add_static(Vec3(0.5 * inner, 0.5 * t, 0.5 * height), Vec3(0, -h + 0.5 * t, 0.5 * height));
  add_static(Vec3(0.5 * inner, 0.5 * t, 0.5 * height), Vec3(0, h - 0.5 * t, 0.5 * height));
  return w;
}

// `count` bodies of one shape on a grid of `per_side` x `per_side` cells of
// width `cell`, layer above layer from `z0`, each turned a little about a
// random axis (fixed seed) so that faces do not meet exactly flat.
void drop_grid(World& w, const Shape& shape, int count, int per_side, double cell, double z0, double tilt) {
  w.shapes.push_back(shape);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double offset = -0.5 * cell * (per_side - 1);
  for (int i = 0; i < count; ++i) {
    Body b;
    b.name = "body" + std::to_string(i);
    b.shape = static_cast<int>(w.shapes.size()) - 1;
    b.material = 0;
    const int layer = i / (per_side * per_side), k = i % (per_side * per_side);
    b.x = Vec3(offset + cell * (k % per_side), offset + cell * (k / per_side), z0 + cell * layer);
    const Vec3 axis = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    b.q = Quat(Eigen::AngleAxisd(tilt * u(rng), axis));
    w.assign_mass(b);
    w.bodies.push_back(b);
  }
}

// Cubes of 0.5 m (Cubejam's) in the paper's wood, 5 x 5 a layer dropped into
// a container 3 m wide: 36 fit in a layer at rest, so the pile is
// count / 36 cubes deep.
World cube_pile(int count) {
  World w = container(3.0, 8.0, Material{"wood", 0.3, 0.3, 800.0});
  const Shape cube = Shape::build({ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3::Constant(0.25)))}).value();
  drop_grid(w, cube, count, 5, 0.6, 0.4, 0.1);
  return w;
}

// Spheres of 10 cm (the Hourglass's) in its frictionless glass (ε = 0.7), 10 x
// 10 a layer dropped into a container 1.2 m wide: count / 100 layers.
World sphere_pile(int count) {
  World w = container(1.2, 4.0, Material{"glass", 0.0, 0.7, 800.0});
  const Shape ball = Shape::build({ConvexPart::make_sphere(Vec3::Zero(), 0.05)}).value();
  drop_grid(w, ball, count, 10, 0.115, 0.1, 0.0);
  return w;
}

// Runs `settle` frames untimed, then times one frame per iteration.
void time_frames(benchmark::State& state, World& w, int settle) {
  FrameLoop sim(w);
  for (int f = 0; f < settle; ++f) sim.step();
  double close_pairs = 0, contacts = 0, qps = 0, position_qps = 0, warnings = 0;
  double position = 0, momentum = 0, acceleration = 0, whole = 0;
  for (auto _ : state) {
    const FrameStats s = sim.step();
    close_pairs += s.close_pairs;
    contacts += s.contacts;
    qps += s.qps;
    position_qps += s.position_iterations;
    warnings += s.warnings;
    position += s.position_seconds;
    momentum += s.momentum_seconds;
    acceleration += s.acceleration_seconds;
    whole += s.seconds;
  }
  const auto per_frame = benchmark::Counter::kAvgIterations;
  state.counters["close_pairs"] = benchmark::Counter(close_pairs, per_frame);
  state.counters["contacts"] = benchmark::Counter(contacts, per_frame);
  state.counters["qps"] = benchmark::Counter(qps, per_frame);
  state.counters["position_qps"] = benchmark::Counter(position_qps, per_frame);
  state.counters["warnings"] = benchmark::Counter(warnings, per_frame);
  state.counters["position_ms"] = benchmark::Counter(1e3 * position, per_frame);
  state.counters["momentum_ms"] = benchmark::Counter(1e3 * momentum, per_frame);
  state.counters["acceleration_ms"] = benchmark::Counter(1e3 * acceleration, per_frame);
  state.counters["position_share"] = position / whole;
  state.counters["momentum_share"] = momentum / whole;
  state.counters["acceleration_share"] = acceleration / whole;
}

// Settling: the highest layer of 200 cubes falls 4.6 m (about 30 frames)
// and the spheres' 1.1 m (15 frames); the rest lets the bounces die down.
constexpr int kCubeSettle = 60;
constexpr int kSphereSettle = 45;

void BM_CubePile(benchmark::State& state) {
  World w = cube_pile(static_cast<int>(state.range(0)));
  time_frames(state, w, kCubeSettle);
}
BENCHMARK(BM_CubePile)->ArgName("cubes")->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Iterations(10)->Unit(benchmark::kMillisecond);

void BM_SpherePile(benchmark::State& state) {
  World w = sphere_pile(static_cast<int>(state.range(0)));
  time_frames(state, w, kSphereSettle);
}
BENCHMARK(BM_SpherePile)->ArgName("spheres")->Arg(125)->Arg(250)->Arg(500)->Arg(1000)->Iterations(5)->Unit(benchmark::kMillisecond);

// The paper's Stack, its whole 600 frames from the scene file (Table 2
// averages over the whole animation, cubes falling one after another
// included), so nothing is settled first.
void BM_StackScene(benchmark::State& state) {
  World w = load_scene_file(OBA_SOURCE_DIR "/scenes/stack.json").value();
  time_frames(state, w, 0);
}
BENCHMARK(BM_StackScene)->Iterations(600)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace oba
