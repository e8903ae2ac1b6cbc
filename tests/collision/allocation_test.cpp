// After warm-up, the per-iteration collision work allocates nothing: the
// close pairs, every separating plane, critical vertices and contact points.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "oba/collision/close_pairs.h"
#include "oba/collision/contact_points.h"
#include "oba/collision/critical_vertices.h"
#include "reference.h"
#include "test_world.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Counting replacements of the global allocation functions (this test binary
// only).
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace oba::collision {
namespace {

TEST(Allocation, WarmIterationAllocatesNothing) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  World world;
  testing::add_body(world, {testing::box_part(Vec3(3, 3, 0.5))}, Pose{Vec3(0, 0, -1.9), Quat::Identity()},
                    BodyKind::kStatic);
  for (int i = 0; i < 80; ++i) {
    const Pose pose{Vec3(u(rng), u(rng), u(rng)), reference::random_rotation(rng)};
    if (i % 3 == 0) {
      testing::add_body(world, {ConvexPart::make_polyhedron(reference::random_polyhedron(rng, 30, 0.35))}, pose);
    } else if (i % 3 == 1) {
      testing::add_body(world, {testing::box_part(Vec3(0.3, 0.2, 0.25))}, pose);
    } else {
      testing::add_body(world, {ConvexPart::make_sphere(Vec3::Zero(), 0.3)}, pose);
    }
  }
  std::vector<Pose> p0, p1;
  for (const Body& b : world.bodies) p0.push_back(b.pose());
  p1 = p0;
  for (Pose& p : p1) p.position.x() += 1e-7;

  CollisionDetector detector;
  CriticalVertices critical;
  ContactScratch scratch;
  std::vector<Contact> contacts;
  contacts.reserve(4096);
  size_t overlapping = 0, pairs = 0;
  auto iteration = [&](const std::vector<Pose>& poses) {
    contacts.clear();
    for (const ClosePair& cp : detector.find_close_pairs(world, poses, 0.05)) {
      const PlacedPart a = place(world, poses, cp.parts.body_a, cp.parts.part_a);
      const PlacedPart b = place(world, poses, cp.parts.body_b, cp.parts.part_b);
      find_critical_vertices(a, b, cp.plane, 0.02, critical);
      find_contact_points(a, b, cp.plane, 0.3, scratch, contacts);
      overlapping += cp.plane.overlapping() ? 1 : 0;
      ++pairs;
    }
  };
  const long start = g_allocations.load();
  iteration(p0);
  EXPECT_GT(g_allocations.load(), start);  // the counter works: warm-up allocates
  iteration(p1);
  const long before = g_allocations.load();
  iteration(p0);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(pairs, 60u);        // not vacuous: many pairs,
  EXPECT_GT(overlapping, 10u);  // overlapping ones (separating axes) among them,
  EXPECT_GT(contacts.size(), 20u);  // and contacts generated
}

}  // namespace
}  // namespace oba::collision
