// Collision kernels: distance queries cold and warm, the broad phase on a
// pile of 10,000 bodies, contact generation per pair.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "oba/collision/broad_phase.h"
#include "oba/collision/close_pairs.h"
#include "oba/collision/contact_points.h"
#include "oba/collision/separating_plane.h"

namespace oba::collision {
namespace {

Quat random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Quat(g(rng), g(rng), g(rng), g(rng)).normalized();
}

ConvexPart random_polyhedron(std::mt19937_64& rng, int vertices) {
  // Points on a sphere are all hull vertices.
  std::normal_distribution<double> g;
  for (;;) {
    std::vector<Vec3> cloud;
    for (int i = 0; i < vertices; ++i) cloud.push_back(0.5 * Vec3(g(rng), g(rng), g(rng)).normalized());
    auto poly = ConvexPolyhedron::from_points(cloud);
    if (poly.ok() && static_cast<int>(poly.value().vertices().size()) == vertices) {
      return ConvexPart::make_polyhedron(std::move(poly).value());
    }
  }
}

// 256 pairs a few centimetres apart (the close pairs of a position update),
// each with a second pose of B moved by 1 mm and 0.1°: the motion between
// two iterations.
struct PairSet {
  std::vector<ConvexPart> a, b;
  std::vector<Pose> pa, pb0, pb1;
};

PairSet make_pairs(int vertices) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g;
  PairSet set;
  for (int i = 0; i < 256; ++i) {
    set.a.push_back(vertices == 8 ? ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 0.4, 0.3)))
                                  : random_polyhedron(rng, vertices));
    set.b.push_back(vertices == 8 ? ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.3, 0.5, 0.4)))
                                  : random_polyhedron(rng, vertices));
    set.pa.push_back(Pose{Vec3::Zero(), random_rotation(rng)});
    Pose pb{Vec3::Zero(), random_rotation(rng)};
    const Vec3 dir = Vec3(g(rng), g(rng), g(rng)).normalized();
    // Back B off along dir until it is 2 cm from A.
    PairCache cache;
    NarrowPhaseScratch scratch;
    pb.position = 2.0 * dir;
    const SeparatingPlane plane = separating_plane(PlacedPart(set.a.back(), set.pa.back()),
                                                   PlacedPart(set.b.back(), pb), cache, scratch);
    pb.position -= (plane.distance - 0.02) * plane.n;
    set.pb0.push_back(pb);
    Pose moved = pb;
    moved.position += Vec3(1e-3, 0, 0);
    moved.orientation = (Quat(Eigen::AngleAxisd(2e-3, Vec3::UnitY())) * moved.orientation).normalized();
    set.pb1.push_back(moved);
  }
  return set;
}

void distance(benchmark::State& state, int vertices, bool warm) {
  const PairSet set = make_pairs(vertices);
  std::vector<PairCache> caches(set.a.size());
  NarrowPhaseScratch scratch;
  size_t i = 0, round = 0;
  for (auto _ : state) {
    const Pose& pb = (round & 1) ? set.pb1[i] : set.pb0[i];
    PairCache cold;
    PairCache& cache = warm ? caches[i] : cold;
    benchmark::DoNotOptimize(separating_plane(PlacedPart(set.a[i], set.pa[i]), PlacedPart(set.b[i], pb), cache, scratch));
    if (++i == set.a.size()) {
      i = 0;
      ++round;
    }
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_DistanceBoxBoxCold(benchmark::State& s) { distance(s, 8, false); }
void BM_DistanceBoxBoxWarm(benchmark::State& s) { distance(s, 8, true); }
void BM_Distance50VerticesCold(benchmark::State& s) { distance(s, 50, false); }
void BM_Distance50VerticesWarm(benchmark::State& s) { distance(s, 50, true); }
BENCHMARK(BM_DistanceBoxBoxCold);
BENCHMARK(BM_DistanceBoxBoxWarm);
BENCHMARK(BM_Distance50VerticesCold);
BENCHMARK(BM_Distance50VerticesWarm);

// Overlapping pairs (the separating-axes path), boxes and 50-vertex bodies.
void overlap(benchmark::State& state, int vertices, bool warm) {
  PairSet set = make_pairs(vertices);
  for (size_t k = 0; k < set.a.size(); ++k) {
    const Vec3 in = -0.05 * set.pb0[k].position.normalized();
    set.pb0[k].position += in;
    set.pb1[k].position += in;
  }
  std::vector<PairCache> caches(set.a.size());
  NarrowPhaseScratch scratch;
  size_t i = 0, round = 0;
  for (auto _ : state) {
    const Pose& pb = (round & 1) ? set.pb1[i] : set.pb0[i];
    PairCache cold;
    PairCache& cache = warm ? caches[i] : cold;
    benchmark::DoNotOptimize(separating_plane(PlacedPart(set.a[i], set.pa[i]), PlacedPart(set.b[i], pb), cache, scratch));
    if (++i == set.a.size()) {
      i = 0;
      ++round;
    }
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_OverlapBoxBoxCold(benchmark::State& s) { overlap(s, 8, false); }
void BM_OverlapBoxBoxWarm(benchmark::State& s) { overlap(s, 8, true); }
void BM_Overlap50VerticesCold(benchmark::State& s) { overlap(s, 50, false); }
void BM_Overlap50VerticesWarm(benchmark::State& s) { overlap(s, 50, true); }
BENCHMARK(BM_OverlapBoxBoxCold);
BENCHMARK(BM_OverlapBoxBoxWarm);
BENCHMARK(BM_Overlap50VerticesCold);
BENCHMARK(BM_Overlap50VerticesWarm);

// A pile: boxes on a 25 × 20 grid, 20 layers high, 1 cm apart, each turned
// a little, on a static floor.
World pile(int bodies) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> tilt(-0.05, 0.05);
  World world;
  world.materials.push_back(Material{});
  world.shapes.push_back(Shape::build({ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(15, 15, 0.5)))}).value());
  world.shapes.push_back(Shape::build({ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.25, 0.25, 0.25)))}).value());
  Body floor;
  floor.kind = BodyKind::kStatic;
  floor.shape = 0;
  floor.material = 0;
  floor.x = Vec3(0, 0, -0.5);
  world.bodies.push_back(floor);
  for (int i = 0; static_cast<int>(world.bodies.size()) < bodies + 1; ++i) {
    Body b;
    b.shape = 1;
    b.material = 0;
    b.x = Vec3(0.51 * (i % 25) - 6, 0.51 * ((i / 25) % 20) - 5, 0.26 + 0.51 * (i / 500));
    b.q = Quat(Eigen::AngleAxisd(tilt(rng), Vec3::UnitZ()) * Eigen::AngleAxisd(tilt(rng), Vec3::UnitX()));
    world.assign_mass(b);
    world.bodies.push_back(b);
  }
  return world;
}

void BM_BroadPhasePile10000(benchmark::State& state) {
  const World world = pile(10000);
  std::vector<Pose> poses;
  for (const Body& b : world.bodies) poses.push_back(b.pose());
  std::vector<Pose> moved = poses;
  for (size_t i = 1; i < moved.size(); ++i) moved[i].position.z() -= 1e-3 * static_cast<double>(i % 7);
  BroadPhase broad;
  size_t pairs = 0, round = 0;
  for (auto _ : state) {
    pairs = broad.find_pairs(world, (round++ & 1) ? moved : poses, 0.02).size();
  }
  state.counters["pairs"] = static_cast<double>(pairs);
  state.SetItemsProcessed(state.iterations() * 10000);
}
BENCHMARK(BM_BroadPhasePile10000)->Unit(benchmark::kMillisecond);

// The whole close-pair search (broad phase + every separating plane) on the
// same pile, warm caches.
void BM_ClosePairsPile10000(benchmark::State& state) {
  const World world = pile(10000);
  std::vector<Pose> poses;
  for (const Body& b : world.bodies) poses.push_back(b.pose());
  CollisionDetector detector;
  size_t close = 0;
  for (auto _ : state) close = detector.find_close_pairs(world, poses, 0.02).size();
  state.counters["close_pairs"] = static_cast<double>(close);
}
BENCHMARK(BM_ClosePairsPile10000)->Unit(benchmark::kMillisecond);

void contacts(benchmark::State& state, double angle) {
  const ConvexPart cube = ConvexPart::make_polyhedron(ConvexPolyhedron::box(Vec3(0.5, 0.5, 0.5)));
  const PlacedPart a(cube, Pose{});
  const PlacedPart b(cube, Pose{Vec3(0.1, 0, 1.0), Quat(Eigen::AngleAxisd(angle, Vec3::UnitZ()))});
  PairCache cache;
  NarrowPhaseScratch scratch;
  const SeparatingPlane plane = separating_plane(a, b, cache, scratch);
  ContactScratch cs;
  std::vector<Contact> out;
  for (auto _ : state) {
    out.clear();
    benchmark::DoNotOptimize(find_contact_points(a, b, plane, 1e-3, cs, out));
  }
  state.counters["contacts"] = static_cast<double>(out.size());
  state.SetItemsProcessed(state.iterations());
}
void BM_ContactsTurnedCubeOnCube(benchmark::State& s) { contacts(s, 0.5); }
void BM_ContactsAlignedCubeOnCube(benchmark::State& s) { contacts(s, 0.0); }
BENCHMARK(BM_ContactsTurnedCubeOnCube);
BENCHMARK(BM_ContactsAlignedCubeOnCube);

}  // namespace
}  // namespace oba::collision
