// Each kind of problem a scene can have is reported on its own line as
// <file>:<JSON pointer>: <reason> (or <file>:<line>:<column>: for bad JSON).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "scene_test_util.h"

namespace oba {
namespace {

using nlohmann::json;
using test::load_error;
using test::minimal_scene;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

TEST(SceneErrors, MinimalSceneLoads) { EXPECT_EQ(load_error(minimal_scene()), "OK"); }

TEST(SceneErrors, MalformedJsonGivesLineAndColumn) {
  // The stray word starts at line 3, column 3.
  EXPECT_THAT(load_error("{\n  \"frames\": 10,\n  oops: 1\n}"), StartsWith("t.json:3:3: syntax error"));
  EXPECT_THAT(load_error("{\"frames\": [1, 2,\n\n"), StartsWith("t.json:3:1: "));
  EXPECT_THAT(load_error(""), StartsWith("t.json:1:1: "));
}

TEST(SceneErrors, NanLiteralIsNotJson) {
  // JSON has no NaN: it fails as a literal at its first letter.
  EXPECT_THAT(load_error("{\"frame_time\": NaN}"), StartsWith("t.json:1:16: syntax error"));
}

TEST(SceneErrors, OverflowingNumberIsReportedWhereItIs) {
  // At the number's first character.
  EXPECT_EQ(load_error("{\n \"gravity\": [0, 0, 1e400]}"), "t.json:2:20: number overflow parsing '1e400'");
  EXPECT_EQ(load_error("{\"frame_time\": -1e999}"), "t.json:1:16: number overflow parsing '-1e999'");
}

TEST(SceneErrors, DuplicateKeyInOneObject) {
  EXPECT_THAT(load_error("{\"frames\": 1, \"bodies\": [{\"name\": \"a\", \"name\": \"b\"}]}"),
              HasSubstr("t.json:/bodies/0/name: duplicate key 'name'"));
}

TEST(SceneErrors, NestingTooDeep) {
  const std::string deep = "{\"description\": " + std::string(200, '[') + std::string(200, ']') + "}";
  EXPECT_THAT(load_error(deep), HasSubstr("nested deeper than 64 levels"));
}

TEST(SceneErrors, UnknownKeyListsTheAllowedOnes) {
  json s = minimal_scene();
  s["bodies"][1]["colour"] = {1, 0, 0};
  EXPECT_EQ(load_error(s),
            "t.json:/bodies/1/colour: unknown key 'colour' (allowed: name, shape, material, kind, position, "
            "orientation, velocity, angular_velocity, color, path, array)");
  s = minimal_scene();
  s["materials"][0]["frction"] = 0.5;
  EXPECT_THAT(load_error(s), StartsWith("t.json:/materials/0/frction: unknown key 'frction' (allowed: name, "));
}

TEST(SceneErrors, WrongType) {
  json s = minimal_scene();
  s["frames"] = "ten";
  s["bodies"][1]["position"] = "up";
  s["materials"][0]["name"] = 7;
  const std::string e = load_error(s);
  EXPECT_THAT(e, HasSubstr("t.json:/frames: must be an integer between 0 and 2147483647, got \"ten\""));
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/1/position: must be an array of 3 numbers [x, y, z], got \"up\""));
  EXPECT_THAT(e, HasSubstr("t.json:/materials/0/name: must be a string, got 7"));
}

TEST(SceneErrors, MissingRequiredKey) {
  json s = minimal_scene();
  s["bodies"][1].erase("shape");
  s["shapes"][0].erase("half_extents");
  const std::string e = load_error(s);
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/1: missing required key 'shape'"));
  EXPECT_THAT(e, HasSubstr("t.json:/shapes/0: missing required key 'half_extents'"));
  EXPECT_THAT(load_error("{}"), HasSubstr("t.json:/: missing required key 'bodies'"));
}

TEST(SceneErrors, NonPositiveDensityAndSize) {
  json s = minimal_scene();
  s["materials"][0]["density"] = -1;
  s["shapes"][0]["half_extents"] = {0.5, 0, 0.5};
  const std::string e = load_error(s);
  EXPECT_THAT(e, HasSubstr("t.json:/materials/0/density: must be positive, got -1"));
  EXPECT_THAT(e, HasSubstr("t.json:/shapes/0/half_extents/1: must be positive, got 0"));
}

TEST(SceneErrors, MassThatIsNotPositiveAndFinite) {
  // A valid density and a valid size whose product overflows.
  json s = minimal_scene();
  s["materials"][0]["density"] = 1e308;
  s["shapes"][0]["half_extents"] = {1000, 1000, 1000};
  EXPECT_THAT(load_error(s), HasSubstr("t.json:/bodies/1: mass must be positive and finite, got inf"));
}

TEST(SceneErrors, ZeroQuaternionAndZeroAxis) {
  json s = minimal_scene();
  s["bodies"][1]["orientation"] = {0, 0, 0, 0};
  s["bodies"][2]["orientation"] = {{"axis", {0, 0, 0}}, {"degrees", 30}};
  const std::string e = load_error(s);
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/1/orientation: a quaternion must not be zero"));
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/2/orientation/axis: a rotation axis must not be zero"));
}

TEST(SceneErrors, MissingMeshFile) {
  json s = minimal_scene();
  s["shapes"][0] = {{"name", "cube"}, {"type", "obj"}, {"file", "no_such_mesh.obj"}};
  EXPECT_EQ(load_error(s), "t.json:/shapes/0/file: " + test::kDataDir + "/no_such_mesh.obj: no such file");
}

TEST(SceneErrors, ObjParseErrorHasItsLine) {
  json s = minimal_scene();
  s["shapes"][0] = {{"name", "cube"}, {"type", "obj"}, {"file", "bad_vertex.obj"}};
  EXPECT_EQ(load_error(s),
            "t.json:/shapes/0/file: " + test::kDataDir + "/bad_vertex.obj:4: a vertex needs 3 coordinates, got 2");
}

TEST(SceneErrors, DegenerateHull) {
  json s = minimal_scene();
  s["shapes"][0] = {{"name", "cube"}, {"type", "hull"}, {"points", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}}};
  EXPECT_EQ(load_error(s),
            "t.json:/shapes/0/points: degenerate hull: the points are coplanar or collinear: their hull has no volume");
  s["shapes"][0]["points"] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THAT(load_error(s), HasSubstr("t.json:/shapes/0/points: degenerate hull: a convex polyhedron needs at "
                                       "least 4 points, got 3"));
}

TEST(SceneErrors, JointNamingAMissingBody) {
  json s = minimal_scene();
  s["joints"] = {{{"bodies", {"a", "ghost"}}, {"point", {0, 0, 2}}}};
  EXPECT_EQ(load_error(s), "t.json:/joints/0/bodies/1: no body named 'ghost' (defined: a, b, floor)");
}

TEST(SceneErrors, ReferencesToMissingShapeMaterialPath) {
  json s = minimal_scene();
  s["bodies"][1]["shape"] = "sphere";
  s["bodies"][2]["material"] = "steel";
  s["bodies"].push_back({{"name", "arm"}, {"kind", "animated"}, {"shape", "cube"}, {"material", "wood"},
                         {"path", "swing"}});
  const std::string e = load_error(s);
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/1/shape: no shape named 'sphere' (defined: cube, slab)"));
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/2/material: no material named 'steel' (defined: wood)"));
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/3/path: no path named 'swing' (none is defined)"));
}

TEST(SceneErrors, DuplicateNames) {
  json s = minimal_scene();
  s["materials"].push_back({{"name", "wood"}});
  s["bodies"][2]["name"] = "a";
  const std::string e = load_error(s);
  EXPECT_THAT(e, HasSubstr("t.json:/materials/1/name: duplicate material name 'wood' (first defined at /materials/0)"));
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/2/name: duplicate body name 'a' (first defined at /bodies/1)"));
}

TEST(SceneErrors, AnimatedBodyWithoutPath) {
  json s = minimal_scene();
  s["bodies"][1]["kind"] = "animated";
  s["bodies"][1].erase("position");
  EXPECT_EQ(load_error(s), "t.json:/bodies/1: an animated body needs a 'path'");
}

TEST(SceneErrors, KindSpecificKeys) {
  json s = minimal_scene();
  s["bodies"][0]["velocity"] = {1, 0, 0};
  s["bodies"][1]["path"] = "p";
  const std::string e = load_error(s);
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/0/velocity: a static body never moves: it cannot have a velocity"));
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/1/path: only an animated body follows a path"));
}

TEST(SceneErrors, KeyframesMustIncreaseInTime) {
  json s = minimal_scene();
  s["paths"] = {{{"name", "p"},
                 {"keyframes",
                  {{{"time", 0}, {"position", {0, 0, 0}}},
                   {{"time", 2}, {"position", {1, 0, 0}}},
                   {{"time", 1}, {"position", {2, 0, 0}}}}}}};
  EXPECT_EQ(load_error(s), "t.json:/paths/0/keyframes/2/time: keyframe times must increase: got 1 after 2");
}

TEST(SceneErrors, FramesAndFrameTime) {
  json s = minimal_scene();
  s["frames"] = -1;
  s["frame_time"] = 0;
  const std::string e = load_error(s);
  EXPECT_THAT(e, HasSubstr("t.json:/frames: must be an integer between 0 and 2147483647, got -1"));
  EXPECT_THAT(e, HasSubstr("t.json:/frame_time: must be positive, got 0"));
  s["frames"] = 2.5;
  EXPECT_THAT(load_error(s), HasSubstr("t.json:/frames: must be an integer between 0 and 2147483647, got 2.5"));
}

// JSON keeps 60.0 apart from 60, and so does the loader; the message says
// that the ".0" is what makes the number a non-integer, for every integer field.
TEST(SceneErrors, IntegerWrittenAsDecimalSaysWhy) {
  json s = minimal_scene();
  s["frames"] = 60.0;
  s["solver"] = {{"max_position_iterations", 20.0}, {"acceleration_iterations", 1e9}, {"hybrid", {{"c_max", 1.0}}}};
  s["bodies"][1]["array"] = {{"count", {2.0, 1, 1}}, {"spacing", {2, 0, 0}}, {"jitter", {{"seed", 7.0}}}};
  s["events"] = {{{"type", "blast"}, {"frame", 3.0}, {"center", {0, 0, 0}}, {"radius", 1}, {"impulse", 5}}};
  const std::string e = load_error(s);
  const std::string why = ".0: the \".0\" (or an exponent) makes a JSON number a non-integer";
  EXPECT_THAT(e, HasSubstr("t.json:/frames: must be an integer between 0 and 2147483647, got 60" + why + "; write 60"));
  EXPECT_THAT(e, HasSubstr("/solver/max_position_iterations: must be an integer between 1 and 1000000, got 20" + why));
  // Out of range as well: no "write ..." then.
  const std::string too_many = "/solver/acceleration_iterations: must be an integer between 1 and 1000, got 1000000000";
  EXPECT_THAT(e, HasSubstr(too_many + why));
  EXPECT_THAT(e, Not(HasSubstr(too_many + why + "; write")));
  EXPECT_THAT(e, HasSubstr("/solver/hybrid/c_max: must be an integer between 0 and 1000000, got 1" + why));
  EXPECT_THAT(e, HasSubstr("/bodies/1/array/count/0: must be an integer between 1 and 100000, got 2" + why));
  EXPECT_THAT(e, HasSubstr("/bodies/1/array/jitter/seed: must be an integer between 0 and 2147483647, got 7" + why));
  EXPECT_THAT(e, HasSubstr("/events/0/frame: must be an integer between 0 and 2147483647, got 3" + why));
}

TEST(SceneErrors, EveryProblemOnItsOwnLine) {
  json s = minimal_scene();
  s["frame_time"] = -0.1;
  s["materials"][0]["restitution"] = 2;
  s["bodies"][1]["velocity"] = {0, 0, "fast"};
  s["events"] = {{{"type", "blast"}, {"frame", 3}, {"center", {0, 0, 0}}, {"radius", -1}, {"impulse", 5}}};
  EXPECT_EQ(load_error(s),
            "t.json:/frame_time: must be positive, got -0.10000000000000001\n"
            "t.json:/materials/0/restitution: must lie in [0, 1], got 2\n"
            "t.json:/bodies/1/velocity/2: must be a number, got \"fast\"\n"
            "t.json:/events/0/radius: must be positive, got -1");
}

TEST(SceneErrors, SolverSettings) {
  json s = minimal_scene();
  s["solver"] = {{"objective", "speed"}, {"rotation_bound", 4}, {"look_ahead", 1}, {"qp_backend", "cplex"},
                 {"hybrid", {{"c_max", -1}}}, {"sleep", {{"frames", 0}, {"linear_speed", -1}, {"on", true}}},
                 {"threads", -2}};
  EXPECT_EQ(load_error(s),
            "t.json:/solver/objective: must be one of diameter, mass, got \"speed\"\n"
            "t.json:/solver/look_ahead: must be true or false, got 1\n"
            "t.json:/solver/qp_backend: must be one of oba, clp, got \"cplex\"\n"
            "t.json:/solver/hybrid/c_max: must be an integer between 0 and 1000000, got -1\n"
            "t.json:/solver/sleep/on: unknown key 'on' (allowed: enabled, linear_speed, angular_speed, frames)\n"
            "t.json:/solver/sleep/linear_speed: must not be negative, got -1\n"
            "t.json:/solver/sleep/frames: must be an integer between 1 and 1000000, got 0\n"
            "t.json:/solver/threads: must be an integer between 0 and 1024, got -2\n"
            // A number in its type's range but not the setting's: the builder's check, after the reading.
            "t.json:/solver/rotation_bound: must be at most π radians, got 4");
}

TEST(SceneErrors, ControlCharactersStayOnOneLine) {
  // A key may hold a newline; the problem must still be one line.
  EXPECT_EQ(load_error("{\"ev\\nts\": 1, \"bodies\": []}"),
            "t.json:/ev\\nts: unknown key 'ev\\nts' (allowed: name, description, gravity, frame_time, frames, "
            "solver, materials, shapes, paths, bodies, joints, events)\n"
            "t.json:/bodies: a scene needs at least one body");
}

TEST(SceneErrors, PointerEscapesKeys) {
  json s = minimal_scene();
  s["materials"][0]["a/b~c"] = 1;
  EXPECT_THAT(load_error(s), StartsWith("t.json:/materials/0/a~1b~0c: unknown key 'a/b~c'"));
}

TEST(SceneErrors, TooManyBodies) {
  json s = minimal_scene();
  s["bodies"][1]["array"] = {{"count", {1000, 1000, 1}}, {"spacing", {2, 2, 0}}};
  EXPECT_THAT(load_error(s), HasSubstr("t.json:/bodies/1/array: the scene would have more than 100000 bodies"));
}

TEST(SceneErrors, OverlappingCompoundPartsAreBounded) {
  // Forty identical boxes: inclusion–exclusion would need 2^40 intersections.
  json s = minimal_scene();
  json parts = json::array();
  for (int i = 0; i < 40; ++i) parts.push_back({{"type", "box"}, {"half_extents", {0.5, 0.5, 0.5}}});
  s["shapes"][0] = {{"name", "cube"}, {"type", "compound"}, {"parts", parts}};
  EXPECT_THAT(load_error(s), HasSubstr("t.json:/shapes/0: its parts overlap too much"));
}

TEST(SceneErrors, BodiesOverlappingAtTheStart) {
  json s = minimal_scene();
  s["bodies"][2]["position"] = {0.1, 0, 1.5};  // 0.5 m into a
  EXPECT_EQ(load_error(s),
            "t.json:/bodies/1: body 'a' overlaps body 'b' (/bodies/2) by 0.5 m at the start (parts 0 and 0; at most "
            "1.73e-06 m is allowed: solver.overlap_tolerance times the smaller diameter)");
  // Overlapping by a tenth of a millimetre is overlapping too.
  s["bodies"][1]["position"] = {0, 0, 0.5};
  s["bodies"][2]["position"] = {0, 0, 1.4999};
  EXPECT_THAT(load_error(s), HasSubstr("by 0.0001 m at the start"));
  // Resting on the floor, or touching each other, is contact, not overlap.
  s["bodies"][1]["position"] = {0, 0, 0.5};
  s["bodies"][2]["position"] = {0, 0, 1.5};
  EXPECT_EQ(load_error(s), "OK");
  // Static bodies may overlap each other: they never collide.
  s["bodies"].push_back({{"name", "block"}, {"kind", "static"}, {"shape", "slab"}, {"material", "wood"},
                         {"position", {0, 0, -1}}});
  EXPECT_EQ(load_error(s), "OK");
}

TEST(SceneErrors, CoordinatesBeyondAThousandKilometres) {
  json s = minimal_scene();
  s["bodies"][1]["position"] = {0, 0, 2e6};
  s["bodies"][2]["array"] = {{"count", {1, 1, 3}}, {"spacing", {0, 0, 6e5}}};
  const std::string e = load_error(s);
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/1/position/2: must lie within ±1000000 m, got 2000000"));
  EXPECT_THAT(e, HasSubstr("t.json:/bodies/2/array: copy b[2] would lie beyond ±1e6 m"));
}

TEST(SceneErrors, FileThatDoesNotExist) {
  Result<World> w = load_scene_file(test::kDataDir + "/missing_scene.json");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error(), test::kDataDir + "/missing_scene.json: no such file");
}

// Refused from its size alone: a sparse file of 4 GiB would take a minute and
// as many gigabytes of memory to read.
TEST(SceneErrors, FileAboveTheSizeLimitIsRefusedUnread) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "oba_huge_scene.json";
  for (const std::uintmax_t size : {kMaxSceneBytes + 1, std::uintmax_t{4} << 30}) {
    { std::ofstream(path) << "{}"; }
    std::filesystem::resize_file(path, size);
    const auto start = std::chrono::steady_clock::now();
    Result<World> w = load_scene_file(path);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_FALSE(w.ok());
    EXPECT_EQ(w.error(), path.string() + ": " + std::to_string(size) +
                             " bytes is more than the 64 MiB a scene file may have (large meshes belong in OBJ or STL files)");
    EXPECT_LT(seconds, 1.0);
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace oba
