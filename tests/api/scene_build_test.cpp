// oba::Scene built in code (api/scene.h): the same world as the same scene
// loaded from JSON, and every refused definition reported with its place.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "oba/oba.h"

namespace oba {
namespace {

using ::testing::HasSubstr;

// A floor, a column of two cubes, a ball, a hanging stick on a joint and a
// blast: every kind of definition.
constexpr const char* kSceneJson = R"({
  "name": "built",
  "frames": 60,
  "materials": [{"name": "wood", "friction": 0.4, "restitution": 0.2, "density": 700},
                {"name": "rubber", "friction": 0.9, "restitution": 0.6, "density": 1100}],
  "shapes": [{"name": "slab", "type": "box", "half_extents": [2, 2, 0.1]},
             {"name": "cube", "type": "box", "half_extents": [0.1, 0.1, 0.1]},
             {"name": "ball", "type": "sphere", "radius": 0.08},
             {"name": "tee", "type": "compound", "parts": [
                {"type": "box", "half_extents": [0.2, 0.03, 0.03]},
                {"type": "box", "half_extents": [0.03, 0.03, 0.15], "position": [0, 0, -0.15]}]}],
  "bodies": [{"name": "floor", "shape": "slab", "material": "wood", "kind": "static", "position": [0, 0, -0.1]},
             {"name": "low", "shape": "cube", "material": "wood", "position": [0, 0, 0.1]},
             {"name": "high", "shape": "cube", "material": "wood", "position": [0.02, 0, 0.35],
              "orientation": {"axis": [0, 0, 1], "degrees": 20}},
             {"name": "ball", "shape": "ball", "material": "rubber", "position": [0.6, 0, 0.5],
              "velocity": [-1, 0, 0], "angular_velocity": [0, 2, 0]},
             {"name": "tee", "shape": "tee", "material": "wood", "position": [-0.8, 0, 1.2]}],
  "joints": [{"bodies": ["tee"], "point": [-1.0, 0, 1.2]}],
  "events": [{"type": "blast", "frame": 30, "center": [0, 0, 0], "radius": 0.5, "impulse": 0.2}]
})";

Scene built_in_code() {
  Scene scene;
  scene.set_name("built");
  SimulationSettings settings;
  settings.frames = 60;
  EXPECT_TRUE(scene.set_settings(settings).ok());
  const MaterialId wood = scene.add_material({.name = "wood", .friction = 0.4, .restitution = 0.2, .density = 700})
                              .value();
  const MaterialId rubber =
      scene.add_material({.name = "rubber", .friction = 0.9, .restitution = 0.6, .density = 1100}).value();
  const ShapeId slab = scene.add_shape(ShapeDef::box({2, 2, 0.1})).value();
  const ShapeId cube = scene.add_shape(ShapeDef::box({0.1, 0.1, 0.1})).value();
  const ShapeId ball = scene.add_shape(ShapeDef::sphere(0.08)).value();
  const ShapeId tee = scene
                          .add_shape(ShapeDef::compound({PartDef::box({0.2, 0.03, 0.03}),
                                                         PartDef::box({0.03, 0.03, 0.15}, Pose{{0, 0, -0.15}})}))
                          .value();
  BodyDef floor{.name = "floor", .kind = BodyKind::kStatic, .shape = slab, .material = wood};
  floor.pose.position = {0, 0, -0.1};
  BodyDef low{.name = "low", .shape = cube, .material = wood};
  low.pose.position = {0, 0, 0.1};
  BodyDef high{.name = "high", .shape = cube, .material = wood};
  high.pose = {{0.02, 0, 0.35}, Quat(Eigen::AngleAxisd(20.0 * std::numbers::pi / 180.0, Vec3::UnitZ()))};
  BodyDef rolling{.name = "ball", .shape = ball, .material = rubber};
  rolling.pose.position = {0.6, 0, 0.5};
  rolling.velocity = {-1, 0, 0};
  rolling.angular_velocity = {0, 2, 0};
  BodyDef hanging{.name = "tee", .shape = tee, .material = wood};
  hanging.pose.position = {-0.8, 0, 1.2};
  for (const BodyDef& b : {floor, low, high, rolling}) EXPECT_TRUE(scene.add_body(b).ok());
  const BodyId stick = scene.add_body(hanging).value();
  EXPECT_TRUE(scene.add_joint({.a = stick, .point = {-1.0, 0, 1.2}}).ok());
  EXPECT_TRUE(scene.add_blast({.frame = 30, .center = {0, 0, 0}, .radius = 0.5, .impulse = 0.2}).ok());
  return scene;
}

std::uint64_t hash_after(const Scene& scene, int frames) {
  Result<Simulation> sim = Simulation::create(scene);
  EXPECT_TRUE(sim.ok()) << (sim.ok() ? "" : sim.error());
  EXPECT_TRUE(sim.value().step(frames).ok());
  return sim.value().state_hash();
}

TEST(SceneBuild, AWorldBuiltInCodeIsTheSameAsTheSameSceneFromJson) {
  Result<Scene> loaded = Scene::parse(kSceneJson);
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  const Scene code = built_in_code();
  EXPECT_EQ(code.body_count(), 5);
  EXPECT_EQ(code.find_body("tee"), loaded.value().find_body("tee"));
  const std::uint64_t from_json = hash_after(loaded.value(), 60);
  EXPECT_EQ(hash_after(code, 60), from_json);
  // Not a hash of nothing: the bodies moved (the ball rolls, the tee swings).
  EXPECT_NE(from_json, hash_after(loaded.value(), 0));
}

TEST(SceneBuild, ACopyIsIndependent) {
  Scene a = built_in_code();
  Scene b = a;
  const ShapeId cube = ShapeId{1};
  BodyDef extra{.name = "extra", .shape = cube, .material = MaterialId{0}};
  extra.pose.position = {1.2, 1.2, 0.1};
  ASSERT_TRUE(b.add_body(extra).ok());
  EXPECT_EQ(a.body_count(), 5);
  EXPECT_EQ(b.body_count(), 6);
  EXPECT_FALSE(a.find_body("extra").has_value());
}

TEST(SceneBuild, AnUnknownIdIsRefusedWithItsPlaceAndTheSceneStaysAsItWas) {
  Scene scene = built_in_code();
  BodyDef stray{.name = "stray", .shape = ShapeId{17}, .material = MaterialId{-1}};
  Result<BodyId> id = scene.add_body(stray);
  ASSERT_FALSE(id.ok());
  // Both problems at once, each where a scene file would have it.
  ASSERT_EQ(id.diagnostics().size(), 2u);
  EXPECT_EQ(id.diagnostics()[0].pointer, "/bodies/5/shape");
  EXPECT_THAT(id.diagnostics()[0].message, HasSubstr("names no shape"));
  EXPECT_EQ(id.diagnostics()[1].pointer, "/bodies/5/material");
  EXPECT_THAT(id.error(), HasSubstr("built:/bodies/5/shape: names no shape"));
  EXPECT_EQ(scene.body_count(), 5);
  Result<JointId> joint = scene.add_joint({.a = BodyId{42}});
  ASSERT_FALSE(joint.ok());
  EXPECT_EQ(joint.diagnostics()[0].pointer, "/joints/1/bodies");
}

TEST(SceneBuild, ADegenerateHullIsRefused) {
  Scene scene;
  Result<ShapeId> flat = scene.add_shape(ShapeDef::hull({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}));
  ASSERT_FALSE(flat.ok());
  // A shape of one part is placed as a file writes it: the part is the shape.
  EXPECT_EQ(flat.diagnostics()[0].pointer, "/shapes/0/points");
  EXPECT_THAT(flat.error(), HasSubstr("degenerate hull"));
  Result<ShapeId> none = scene.add_shape(ShapeDef{});
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.error(), HasSubstr("at least one part"));
  Result<ShapeId> missing = scene.add_shape(ShapeDef::mesh("no/such/file.obj"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.diagnostics()[0].pointer, "/shapes/0/file");
  Result<ShapeId> pair = scene.add_shape(ShapeDef::compound({PartDef::box({1, 1, 1}), PartDef::sphere(-1)}));
  ASSERT_FALSE(pair.ok());
  EXPECT_EQ(pair.diagnostics()[0].pointer, "/shapes/0/parts/1/radius");
  PartDef odd = PartDef::box({1, 1, 1});
  odd.kind = static_cast<PartDef::Kind>(42);
  EXPECT_THAT(scene.add_shape(ShapeDef{{odd}}).error(), HasSubstr("/shapes/0/kind: must be one of box"));
  // The refused shapes took no id: the next is the first.
  EXPECT_EQ(scene.add_shape(ShapeDef::box({1, 1, 1})).value(), ShapeId{0});
}

TEST(SceneBuild, NonFiniteNumbersAreRefusedEachAtItsCoordinate) {
  Scene scene = built_in_code();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  BodyDef b{.name = "bad", .shape = ShapeId{1}, .material = MaterialId{0}};
  b.pose.position = {1.5, 1.5, 0.1};
  b.velocity = {nan, 0, 0};
  b.angular_velocity = {0, 0, std::numeric_limits<double>::infinity()};
  Result<BodyId> id = scene.add_body(b);
  ASSERT_FALSE(id.ok());
  ASSERT_EQ(id.diagnostics().size(), 2u);
  EXPECT_EQ(id.diagnostics()[0].pointer, "/bodies/5/velocity/0");
  EXPECT_EQ(id.diagnostics()[0].message, "must be finite, got nan");
  EXPECT_EQ(id.diagnostics()[1].pointer, "/bodies/5/angular_velocity/2");
  Result<MaterialId> m = scene.add_material({.name = "odd", .friction = -1, .density = nan});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.diagnostics().size(), 2u);
  SimulationSettings s;
  s.frame_time = 0;
  s.solver.rotation_bound = 4;
  Status st = scene.set_settings(s);
  ASSERT_FALSE(st.ok());
  ASSERT_EQ(st.diagnostics().size(), 2u);
  EXPECT_EQ(st.diagnostics()[0].pointer, "/frame_time");
  EXPECT_EQ(st.diagnostics()[1].pointer, "/solver/rotation_bound");
  EXPECT_EQ(scene.settings().frames, 60);  // refused settings are not taken
}

TEST(SceneBuild, TheSameValueIsRefusedAsAFileRefusesIt) {
  // Speeds beyond 1e5 (a speed of 1e200 used to overflow the QPs) and every
  // bad coordinate, in code and in a file alike.
  Scene scene = built_in_code();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  BodyDef fast{.name = "fast", .shape = ShapeId{1}, .material = MaterialId{0}};
  fast.pose.position = {nan, nan, 0.1};
  fast.velocity = {1e200, 0, 0};
  Result<BodyId> id = scene.add_body(fast);
  ASSERT_FALSE(id.ok());
  ASSERT_EQ(id.diagnostics().size(), 3u);
  EXPECT_EQ(id.diagnostics()[0].pointer, "/bodies/5/position/0");
  EXPECT_EQ(id.diagnostics()[1].pointer, "/bodies/5/position/1");
  EXPECT_EQ(id.diagnostics()[2].pointer, "/bodies/5/velocity/0");
  Result<Scene> file = Scene::parse(R"({"materials": [{"name": "wood"}],
    "shapes": [{"name": "cube", "type": "box", "half_extents": [0.1, 0.1, 0.1]}],
    "bodies": [{"name": "fast", "shape": "cube", "material": "wood", "velocity": [1e200, 0, 0]}]})");
  ASSERT_FALSE(file.ok());
  EXPECT_EQ(file.diagnostics()[0].pointer, "/bodies/0/velocity/0");
  EXPECT_EQ(file.diagnostics()[0].message, id.diagnostics()[2].message);
  // A quaternion that is not unit is normalised, as a file's is; a zero one
  // is no rotation, with the file's words.
  BodyDef turned{.name = "turned", .shape = ShapeId{1}, .material = MaterialId{0}};
  turned.pose = {{1.5, 1.5, 0.1}, Quat(2, 0, 0, 0)};
  ASSERT_TRUE(scene.add_body(turned).ok());
  BodyDef zero = turned;
  zero.name = "zero";
  zero.pose.orientation = Quat(0, 0, 0, 0);
  Result<BodyId> none = scene.add_body(zero);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.diagnostics()[0].pointer, "/bodies/6/orientation");  // where a file has it
  Result<Scene> zero_file = Scene::parse(R"({"materials": [{"name": "wood"}],
    "shapes": [{"name": "cube", "type": "box", "half_extents": [0.1, 0.1, 0.1]}],
    "bodies": [{"name": "zero", "shape": "cube", "material": "wood", "orientation": [0, 0, 0, 0]}]})");
  ASSERT_FALSE(zero_file.ok());
  EXPECT_EQ(zero_file.diagnostics()[0].message, none.diagnostics()[0].message);
  BodyDef strange = turned;
  strange.name = "strange";
  strange.kind = static_cast<BodyKind>(7);
  EXPECT_THAT(scene.add_body(strange).error(), HasSubstr("/bodies/6/kind: must be one of dynamic"));
}

TEST(SceneBuild, AnEmptySceneIsNoSimulation) {
  Result<Simulation> sim = Simulation::create(Scene());
  ASSERT_FALSE(sim.ok());
  EXPECT_THAT(sim.error(), HasSubstr("a scene needs at least one body"));
}

TEST(SceneBuild, KindsRefuseWhatTheyCannotHave) {
  Scene scene = built_in_code();
  BodyDef moving_wall{.name = "wall", .kind = BodyKind::kStatic, .shape = ShapeId{1}, .material = MaterialId{0}};
  moving_wall.pose.position = {1.5, 0, 0.1};
  moving_wall.velocity = {1, 0, 0};
  Result<BodyId> wall = scene.add_body(moving_wall);
  ASSERT_FALSE(wall.ok());
  EXPECT_THAT(wall.error(), HasSubstr("a static body never moves"));
  BodyDef lost{.name = "arm", .kind = BodyKind::kAnimated, .shape = ShapeId{1}, .material = MaterialId{0}};
  EXPECT_THAT(scene.add_body(lost).error(), HasSubstr("an animated body needs a 'path'"));
  BodyDef twin{.name = "low", .shape = ShapeId{1}, .material = MaterialId{0}};
  twin.pose.position = {1.5, 0, 0.1};
  EXPECT_THAT(scene.add_body(twin).error(), HasSubstr("duplicate body name 'low'"));
  Result<PathId> backwards = scene.add_path({.keys = {{1.0, {}}, {0.5, {}}}});
  ASSERT_FALSE(backwards.ok());
  EXPECT_EQ(backwards.diagnostics()[0].pointer, "/paths/0/keyframes/1/time");
}

TEST(SceneBuild, AnAnimatedBodyFollowsItsPath) {
  Scene scene = built_in_code();
  const PathId path =
      scene.add_path({.keys = {{0.0, Pose{{1.5, 1.5, 0.5}}}, {1.0, Pose{{1.5, 1.5, 1.5}}}}}).value();
  const BodyId lift = scene
                          .add_body({.name = "lift", .kind = BodyKind::kAnimated, .shape = ShapeId{1},
                                     .material = MaterialId{0}, .path = path})
                          .value();
  Result<Simulation> sim = Simulation::create(scene);
  ASSERT_TRUE(sim.ok()) << sim.error();
  ASSERT_TRUE(sim.value().step(15).ok());
  EXPECT_NEAR(sim.value().body(lift).value().position.z(), 1.0, 1e-9);  // half way at t = 0.5 s
}

TEST(SceneBuild, AnOverlappingStartIsRefusedNamingThePair) {
  Scene scene = built_in_code();
  BodyDef sunk{.name = "sunk", .shape = ShapeId{1}, .material = MaterialId{0}};
  sunk.pose.position = {0.05, 0, 0.12};  // inside "low"
  ASSERT_TRUE(scene.add_body(sunk).ok());  // each body alone is valid
  Result<Simulation> sim = Simulation::create(scene);
  ASSERT_FALSE(sim.ok());
  EXPECT_THAT(sim.error(), HasSubstr("body 'low' overlaps body 'sunk'"));
  EXPECT_EQ(sim.diagnostics()[0].pointer, "/bodies/1");
}

TEST(SceneBuild, EvenASmallOverlapAtTheStartIsRefusedWithItsDepth) {
  for (const double overlap : {1e-5, 1e-3, 4e-3}) {
    Scene scene;
    const MaterialId wood = scene.add_material({.name = "wood"}).value();
    const ShapeId cube = scene.add_shape(ShapeDef::box({0.05, 0.05, 0.05})).value();
    BodyDef left{.name = "left", .shape = cube, .material = wood};
    BodyDef right{.name = "right", .shape = cube, .material = wood};
    right.pose.position.x() = 0.1 - overlap;
    ASSERT_TRUE(scene.add_body(left).ok());
    ASSERT_TRUE(scene.add_body(right).ok());
    Result<Simulation> sim = Simulation::create(scene);
    ASSERT_FALSE(sim.ok()) << overlap;
    std::ostringstream depth;
    depth.precision(3);
    depth << "by " << overlap << " m at the start";
    EXPECT_THAT(sim.error(), HasSubstr("body 'left' overlaps body 'right'"));
    EXPECT_THAT(sim.error(), HasSubstr(depth.str()));
  }
}

TEST(SceneBuild, AFileThatIsNotJsonIsReportedByLineAndColumn) {
  Result<Scene> broken = Scene::parse("{\n  \"bodies\": [,]\n}", ".", "broken.json");
  ASSERT_FALSE(broken.ok());
  EXPECT_THAT(broken.error(), HasSubstr("broken.json:2:"));
  EXPECT_EQ(broken.diagnostics()[0].pointer, "");
}

}  // namespace
}  // namespace oba
