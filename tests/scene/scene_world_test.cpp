// A loaded scene is the right World: counts, analytic masses, centres of
// mass moved into place, velocities turned into momenta, joint anchors in
// body coordinates, paths, generated copies, OBJ parts, the bundled scenes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "oba/collision/close_pairs.h"
#include "oba/geometry/rotation.h"
#include "scene_test_util.h"

namespace oba {
namespace {

using nlohmann::json;

World load(const json& scene) {
  Result<World> w = load_scene_text(scene.dump(), test::kDataDir, "t.json");
  EXPECT_TRUE(w.ok()) << w.error();
  return w.ok() ? std::move(w).value() : World{};
}

const Body& body(const World& w, const std::string& name) {
  for (const Body& b : w.bodies) {
    if (b.name == name) return b;
  }
  ADD_FAILURE() << "no body " << name;
  return w.bodies.front();
}

TEST(SceneWorld, SettingsAreRead) {
  json s = test::minimal_scene();
  s["gravity"] = {0, -9.81, 0};
  s["frame_time"] = 0.01;
  s["frames"] = 123;
  s["solver"] = {{"objective", "mass"},         {"close_distance", 0.05},    {"slab_width", 0.03},
                 {"rotation_bound", 0.2},       {"overlap_tolerance", 1e-5}, {"contact_tolerance", 2e-3},
                 {"improvement_tolerance", 1e-4}, {"max_position_iterations", 7}, {"acceleration_iterations", 4},
                 {"restitution_threshold", 0.25}, {"qp_backend", "clp"}, {"hybrid", {{"c_max", 1}, {"v_min", 0.5}}},
                 {"look_ahead", false},
                 {"sleep", {{"enabled", false}, {"linear_speed", 0.02}, {"angular_speed", 0.1}, {"frames", 12}}},
                 {"threads", 3}};
  const World w = load(s);
  EXPECT_EQ(w.name, "t");
  EXPECT_EQ(w.settings.gravity, Vec3(0, -9.81, 0));
  EXPECT_EQ(w.settings.frame_time, 0.01);
  EXPECT_EQ(w.settings.frames, 123);
  const SolverSettings& v = w.settings.solver;
  EXPECT_EQ(v.objective, PositionObjective::kMassWeighted);
  EXPECT_EQ(v.close_distance, 0.05);
  EXPECT_EQ(v.slab_width, 0.03);
  EXPECT_EQ(v.rotation_bound, 0.2);
  EXPECT_EQ(v.overlap_tolerance, 1e-5);
  EXPECT_EQ(v.contact_tolerance, 2e-3);
  EXPECT_EQ(v.improvement_tolerance, 1e-4);
  EXPECT_EQ(v.max_position_iterations, 7);
  EXPECT_EQ(v.acceleration_iterations, 4);
  EXPECT_EQ(v.restitution_threshold, 0.25);
  EXPECT_EQ(v.qp_backend, "clp");
  EXPECT_EQ(v.hybrid_max_collisions, 1);
  EXPECT_EQ(v.hybrid_min_velocity, 0.5);
  EXPECT_FALSE(v.look_ahead);
  EXPECT_FALSE(v.sleep.enabled);
  EXPECT_EQ(v.sleep.linear_speed, 0.02);
  EXPECT_EQ(v.sleep.angular_speed, 0.1);
  EXPECT_EQ(v.sleep.frames, 12);
  EXPECT_EQ(v.threads, 3);
}

TEST(SceneWorld, DefaultsAreThePapers) {
  const World w = load(test::minimal_scene());
  EXPECT_EQ(w.settings.gravity, Vec3(0, 0, -10));
  EXPECT_EQ(w.settings.solver.objective, PositionObjective::kDiameterWeighted);
  EXPECT_EQ(w.settings.solver.rotation_bound, 0.1);
  ASSERT_EQ(w.materials.size(), 1u);
  EXPECT_EQ(w.materials[0].friction, 0.3);
}

TEST(SceneWorld, BoxMassAndMomenta) {
  json s = test::minimal_scene();
  s["shapes"][0]["half_extents"] = {0.5, 1.0, 1.5};  // 1 x 2 x 3 m
  s["bodies"][1]["position"] = {0, 4, 3};
  s["bodies"][1]["velocity"] = {1, 2, 3};
  s["bodies"][1]["angular_velocity"] = {0.5, -1, 2};
  s["bodies"][1]["orientation"] = {{"axis", {1, 1, 0}}, {"degrees", 40}};
  s["bodies"][1]["color"] = {1, 0.5, 0};
  const World w = load(s);
  ASSERT_EQ(w.bodies.size(), 3u);
  const Body& a = body(w, "a");
  const double m = 800.0 * 6.0;
  EXPECT_NEAR(a.mass, m, 1e-9 * m);
  // I = m/12 diag(b² + c², a² + c², a² + b²) for sides a, b, c.
  const Vec3 inertia = m / 12.0 * Vec3(4 + 9, 1 + 9, 1 + 4);
  EXPECT_LT((a.inertia.diagonal() - inertia).norm(), 1e-9 * m);
  EXPECT_NEAR(a.inertia(0, 1), 0.0, 1e-9 * m);
  EXPECT_EQ(a.x, Vec3(0, 4, 3));  // a box's centre of mass is its centre
  const Quat expected(Eigen::AngleAxisd(40 * std::numbers::pi / 180, Vec3(1, 1, 0).normalized()));
  EXPECT_LT(a.q.angularDistance(expected), 1e-12);
  EXPECT_LT((a.p - m * Vec3(1, 2, 3)).norm(), 1e-9 * m);
  EXPECT_LT((a.velocity() - Vec3(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((a.angular_velocity() - Vec3(0.5, -1, 2)).norm(), 1e-12);
  const Mat3 r = expected.toRotationMatrix();
  EXPECT_LT((a.l - r * inertia.asDiagonal() * r.transpose() * Vec3(0.5, -1, 2)).norm(), 1e-9 * m);
  EXPECT_EQ(a.color, Vec3(1, 0.5, 0));
  // Static bodies have infinite mass: zero inverses.
  const Body& floor = body(w, "floor");
  EXPECT_EQ(floor.kind, BodyKind::kStatic);
  EXPECT_EQ(floor.inv_mass, 0.0);
  EXPECT_EQ(floor.inv_inertia, Mat3::Zero());
}

TEST(SceneWorld, QuaternionsAreNormalised) {
  json s = test::minimal_scene();
  s["bodies"][1]["orientation"] = {2, 0, 0, 2};  // 90° about z
  const World w = load(s);
  EXPECT_NEAR(body(w, "a").q.norm(), 1.0, 1e-15);
  EXPECT_LT(body(w, "a").q.angularDistance(Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()))), 1e-12);
}

TEST(SceneWorld, CentreOfMassShift) {
  // Two unit cubes side by side: the centre of mass is at x = 0.5 of the
  // user frame; turned 90° about z it lies at +0.5 in y.
  json s = test::minimal_scene();
  s["shapes"].push_back({{"name", "pair"},
                         {"type", "compound"},
                         {"parts",
                          {{{"type", "box"}, {"half_extents", {0.5, 0.5, 0.5}}},
                           {{"type", "box"}, {"half_extents", {0.5, 0.5, 0.5}}, {"position", {1, 0, 0}}}}}});
  s["bodies"].push_back({{"name", "pair"},
                         {"shape", "pair"},
                         {"material", "wood"},
                         {"position", {10, 0, 5}},
                         {"orientation", {{"axis", {0, 0, 1}}, {"degrees", 90}}}});
  const World w = load(s);
  const Body& pair = body(w, "pair");
  EXPECT_LT((pair.x - Vec3(10, 0.5, 5)).norm(), 1e-12);
  EXPECT_NEAR(pair.mass, 1600.0, 1e-9);
  EXPECT_NEAR(w.shape_of(pair).center_of_mass().x(), 0.5, 1e-12);
  // About its centre: I_zz = m/12 (2² + 1²) for a 2 x 1 x 1 block.
  EXPECT_NEAR(pair.inertia(2, 2), 1600.0 / 12.0 * 5.0, 1e-9);
}

TEST(SceneWorld, ShapeKinds) {
  json s = test::minimal_scene();
  s["shapes"].push_back({{"name", "ball"}, {"type", "sphere"}, {"radius", 0.5}});
  s["shapes"].push_back({{"name", "hex"}, {"type", "prism"}, {"sides", 6}, {"radius", 1}, {"half_height", 0.25}});
  s["shapes"].push_back(
      {{"name", "tet"}, {"type", "hull"}, {"points", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}});
  for (const char* name : {"ball", "hex", "tet"}) {
    s["bodies"].push_back(
        {{"name", name}, {"shape", name}, {"material", "wood"}, {"position", {5.0 * s["bodies"].size(), 0, 0}}});
  }
  const World w = load(s);
  EXPECT_NEAR(body(w, "ball").mass, 800 * 4.0 / 3.0 * std::numbers::pi * 0.125, 1e-9);
  // A regular hexagon of circumradius 1 has area 3√3/2.
  EXPECT_NEAR(body(w, "hex").mass, 800 * 1.5 * std::sqrt(3.0) * 0.5, 1e-9);
  EXPECT_NEAR(body(w, "tet").mass, 800 / 6.0, 1e-9);
  // The tetrahedron's centroid is at 1/4 of each axis of the user frame.
  EXPECT_LT((body(w, "tet").x - Vec3(25, 0, 0) - Vec3(0.25, 0.25, 0.25)).norm(), 1e-12);
}

TEST(SceneWorld, JointAnchorsInBodyCoordinates) {
  json s = test::minimal_scene();
  s["bodies"][1]["orientation"] = {{"axis", {0, 0, 1}}, {"degrees", 90}};
  s["joints"] = {{{"bodies", {"a", "b"}}, {"point", {0, 0, 2}}}, {{"bodies", {"b"}}, {"point", {1, 0, 3}}}};
  const World w = load(s);
  ASSERT_EQ(w.joints.size(), 2u);
  const Joint& ab = w.joints[0];
  EXPECT_EQ(ab.body_a, 1);
  EXPECT_EQ(ab.body_b, 2);
  EXPECT_LT((ab.anchor_a - Vec3(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((ab.anchor_b - Vec3(0, 0, -1)).norm(), 1e-12);
  // A rotated body: world offset (1, 0, 0) is body offset Rᵀ(1, 0, 0).
  s["joints"] = {{{"bodies", {"a"}}, {"point", {1, 0, 1}}}};
  const World turned = load(s);
  EXPECT_EQ(turned.joints[0].body_b, -1);
  EXPECT_LT((turned.joints[0].anchor_a - Vec3(0, -1, 0)).norm(), 1e-12);
  EXPECT_EQ(turned.joints[0].anchor_b, Vec3(1, 0, 1));
  // Every anchor maps back onto the common point.
  const Body& a = body(w, "a");
  const Body& b = body(w, "b");
  EXPECT_LT((a.pose().apply(ab.anchor_a) - b.pose().apply(ab.anchor_b)).norm(), 1e-12);
}

TEST(SceneWorld, AnimatedBodyStartsOnItsPath) {
  json s = test::minimal_scene();
  s["shapes"].push_back(
      {{"name", "tet"}, {"type", "hull"}, {"points", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}});
  s["paths"] = {{{"name", "slide"},
                 {"interpolation", "linear"},
                 {"keyframes",
                  {{{"time", 0}, {"position", {0, 0, 5}}},
                   {{"time", 2}, {"position", {4, 0, 5}}, {"orientation", {{"axis", {0, 0, 1}}, {"degrees", 90}}}}}}}};
  s["bodies"].push_back({{"name", "arm"}, {"kind", "animated"}, {"shape", "tet"}, {"material", "wood"},
                         {"path", "slide"}});
  const World w = load(s);
  const Body& arm = body(w, "arm");
  EXPECT_EQ(arm.kind, BodyKind::kAnimated);
  EXPECT_EQ(arm.inv_mass, 0.0);
  ASSERT_EQ(w.paths.size(), 1u);
  ASSERT_EQ(arm.path, 0);
  // Keys are poses of the shape's frame; the body's path is its centre's.
  const Vec3 c(0.25, 0.25, 0.25);
  EXPECT_LT((arm.x - (Vec3(0, 0, 5) + c)).norm(), 1e-12);
  const Pose end = w.paths[0].sample(2.0).pose;
  EXPECT_LT((end.position - (Vec3(4, 0, 5) + Vec3(-0.25, 0.25, 0.25))).norm(), 1e-12);
  // It moves as its path says at time 0.
  const PathSample start = w.paths[0].sample(0.0);
  EXPECT_EQ(arm.kinematic_v, start.velocity);
  EXPECT_EQ(arm.kinematic_omega, start.angular_velocity);
  EXPECT_GT(arm.kinematic_v.x(), 0.0);
}

TEST(SceneWorld, EventsAreRead) {
  json s = test::minimal_scene();
  s["events"] = {{{"type", "blast"}, {"frame", 30}, {"center", {1, 2, 3}}, {"radius", 4}, {"impulse", 500}}};
  const World w = load(s);
  ASSERT_EQ(w.events.size(), 1u);
  EXPECT_EQ(w.events[0].frame, 30);
  EXPECT_EQ(w.events[0].center, Vec3(1, 2, 3));
  EXPECT_EQ(w.events[0].radius, 4);
  EXPECT_EQ(w.events[0].impulse, 500);
}

TEST(SceneWorld, ArrayGeneratesNamedCopies) {
  json s = test::minimal_scene();
  s["bodies"][2]["array"] = {{"count", {2, 3, 4}}, {"spacing", {1.5, 2, 2.5}}};
  s["bodies"][2]["velocity"] = {0, 0, -1};
  const World w = load(s);
  ASSERT_EQ(w.bodies.size(), 2u + 24u);
  // x varies fastest, then y, then z.
  EXPECT_EQ(w.bodies[2].name, "b[0]");
  EXPECT_EQ(body(w, "b[1]").x, Vec3(1.5, 0, 3));
  EXPECT_EQ(body(w, "b[2]").x, Vec3(0, 2, 3));
  EXPECT_EQ(body(w, "b[23]").x, Vec3(1.5, 4, 3 + 7.5));
  for (size_t i = 2; i < w.bodies.size(); ++i) {
    EXPECT_NEAR(w.bodies[i].mass, 800.0, 1e-9);
    EXPECT_EQ(w.bodies[i].velocity(), Vec3(0, 0, -1));
  }
  // Joints can name the copies.
  s["joints"] = {{{"bodies", {"b[0]", "b[1]"}}, {"point", {0.75, 0, 3}}}};
  EXPECT_EQ(load(s).joints.size(), 1u);
}

TEST(SceneWorld, ArrayJitterIsBoundedAndRepeatable) {
  json s = test::minimal_scene();
  s["bodies"][2]["array"] = {{"count", {5, 5, 4}},
                             {"spacing", {2, 2, 2}},
                             {"jitter", {{"position", 0.1}, {"degrees", 10}, {"seed", 42}}}};
  const World w = load(s);
  ASSERT_EQ(w.bodies.size(), 102u);
  double largest_angle = 0.0;
  for (int n = 0; n < 100; ++n) {
    const Body& b = w.bodies[static_cast<size_t>(2 + n)];
    const Vec3 grid(2.0 * (n % 5), 2.0 * (n / 5 % 5), 3 + 2.0 * (n / 25));
    EXPECT_LE((b.x - grid).cwiseAbs().maxCoeff(), 0.1);
    const double angle = b.q.angularDistance(Quat::Identity());
    EXPECT_LE(angle, 10 * std::numbers::pi / 180 + 1e-12);
    largest_angle = std::max(largest_angle, angle);
  }
  EXPECT_GT(largest_angle, 5 * std::numbers::pi / 180);  // the jitter does something
  const World again = load(s);
  for (size_t i = 0; i < w.bodies.size(); ++i) {
    EXPECT_EQ(again.bodies[i].x, w.bodies[i].x);
    EXPECT_EQ(again.bodies[i].q.coeffs(), w.bodies[i].q.coeffs());
  }
  s["bodies"][2]["array"]["jitter"]["seed"] = 43;
  EXPECT_NE(load(s).bodies[2].x, w.bodies[2].x);
}

TEST(SceneWorld, ObjShapeHasOnePartPerObject) {
  json s = test::minimal_scene();
  s["shapes"].push_back({{"name", "cubes"}, {"type", "obj"}, {"file", "two_cubes.obj"}, {"scale", 2}});
  s["bodies"].push_back({{"name", "cubes"}, {"shape", "cubes"}, {"material", "wood"}, {"position", {10, 0, 0}}});
  const World w = load(s);
  const Body& cubes = body(w, "cubes");
  const Shape& shape = w.shape_of(cubes);
  EXPECT_EQ(shape.parts().size(), 2u);
  // Two cubes of side 2 (scaled), the centre of mass between them.
  EXPECT_NEAR(cubes.mass, 800 * 16.0, 1e-9);
  EXPECT_LT((shape.center_of_mass() - Vec3(3, 1, 1)).norm(), 1e-12);
  EXPECT_LT((cubes.x - Vec3(13, 1, 1)).norm(), 1e-12);
}

TEST(SceneWorld, ObjPartsInsideACompound) {
  json s = test::minimal_scene();
  s["shapes"].push_back({{"name", "mix"},
                         {"type", "compound"},
                         {"parts",
                          {{{"type", "obj"}, {"file", "point_clouds.obj"}},
                           {{"type", "sphere"}, {"radius", 0.5}, {"position", {0, 0, 5}}}}}});
  s["bodies"].push_back({{"name", "mix"}, {"shape", "mix"}, {"material", "wood"}, {"position", {20, 0, 0}}});
  const World w = load(s);
  EXPECT_EQ(w.shape_of(body(w, "mix")).parts().size(), 3u);
  EXPECT_NEAR(body(w, "mix").mass, 800 * (2.0 / 6.0 + 4.0 / 3.0 * std::numbers::pi * 0.125), 1e-9);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SceneWorld, TheDocumentedExampleLoads) {
  // docs/scene-format.md's complete example is the block after its heading.
  const std::string doc = read_text(OBA_SOURCE_DIR "/docs/scene-format.md");
  const size_t heading = doc.find("## Complete example");
  ASSERT_NE(heading, std::string::npos);
  const size_t start = doc.find("```json\n", heading);
  ASSERT_NE(start, std::string::npos);
  const size_t end = doc.find("\n```", start + 8);
  Result<World> w = load_scene_text(doc.substr(start + 8, end - start - 8), OBA_SOURCE_DIR "/scenes", "example");
  ASSERT_TRUE(w.ok()) << w.error();
  EXPECT_GT(w.value().bodies.size(), 10u);
  EXPECT_EQ(w.value().joints.size(), 2u);
  EXPECT_EQ(w.value().events.size(), 1u);
  EXPECT_EQ(w.value().paths.size(), 1u);
}

TEST(SceneWorld, BundledStack) {
  Result<World> loaded = load_scene_file(OBA_SOURCE_DIR "/scenes/stack.json");
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  const World& w = loaded.value();
  EXPECT_EQ(w.name, "stack");
  EXPECT_EQ(w.settings.frames, 600);
  EXPECT_NEAR(w.settings.frame_time, 1.0 / 30.0, 1e-15);
  EXPECT_EQ(w.settings.gravity, Vec3(0, 0, -10));
  int cubes = 0;
  std::vector<std::pair<double, double>> heights;
  for (const Body& b : w.bodies) {
    const Material& m = w.material_of(b);
    EXPECT_EQ(m.friction, 0.3);
    EXPECT_EQ(m.restitution, 0.3);
    EXPECT_EQ(m.density, 800);
    if (!b.is_dynamic()) continue;
    ++cubes;
    EXPECT_NEAR(b.mass, 800.0, 1e-9);
    // Inside the 1.2 m shaft, above the floor, clear of each other.
    double lo = 1e9, hi = -1e9;
    for (const Vec3& v : w.shape_of(b).parts()[0].polyhedron.vertices()) {
      const Vec3 p = b.pose().apply(v);
      EXPECT_LT(std::abs(p.x()), 0.6);
      EXPECT_LT(std::abs(p.y()), 0.6);
      lo = std::min(lo, p.z());
      hi = std::max(hi, p.z());
    }
    EXPECT_GT(lo, 0.0);
    for (const auto& [other_lo, other_hi] : heights) EXPECT_TRUE(hi < other_lo || lo > other_hi);
    heights.emplace_back(lo, hi);
  }
  EXPECT_EQ(cubes, 10);
}

// Every bundled scene (and the example's) starts with no two bodies
// overlapping beyond the overlap tolerance, by the exact narrow phase: the
// loader would refuse one that did, and this names it.
TEST(SceneWorld, EveryBundledSceneStartsApart) {
  int scenes = 0;
  for (const char* folder : {"/scenes", "/scenes/first", "/examples/embed"}) {
    for (const auto& entry : std::filesystem::directory_iterator(std::string(OBA_SOURCE_DIR) + folder)) {
      if (entry.path().extension() != ".json") continue;
      ++scenes;
      Result<World> loaded = load_scene_file(entry.path());
      ASSERT_TRUE(loaded.ok()) << loaded.error();
      const World& w = loaded.value();
      for (const collision::Overlap& o : collision::find_overlaps(w, 0.0, w.settings.solver.overlap_tolerance)) {
        ADD_FAILURE() << entry.path() << ": " << w.bodies[static_cast<size_t>(o.body_a)].name << " overlaps "
                      << w.bodies[static_cast<size_t>(o.body_b)].name << " by " << o.depth << " m";
      }
    }
  }
  EXPECT_GE(scenes, 16);  // the thirteen of scenes/, two first scenes and the example's
}

}  // namespace
}  // namespace oba
