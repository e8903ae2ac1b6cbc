// The pile-1000 recipe at any number of cubes (src/cli/pile_scene.h): at
// 1000 cubes it is scenes/pile-1000.json, body for body and its file byte
// for byte; at other sizes its cubes start apart inside the box, whose walls
// are at least as tall for the pile as pile-1000's; its file reads back as
// the same scene; the largest pile fits a scene and a scene file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "cli/pile_scene.h"
#include "oba/api/scene_impl.h"
#include "oba/api/simulation.h"
#include "oba/scene/overlap_validation.h"
#include "run_oba.h"

namespace oba {
namespace {

const std::filesystem::path kPile1000 = std::filesystem::path(OBA_SOURCE_DIR) / "scenes" / "pile-1000.json";

const World& world_of(const Scene& scene) { return Scene::Impl::of(scene).builder.world(); }

std::uint64_t hash_after(const Scene& scene, int frames) {
  Result<Simulation> sim = Simulation::create(scene);
  EXPECT_TRUE(sim.ok()) << (sim.ok() ? "" : sim.error());
  EXPECT_TRUE(sim.value().step(frames).ok());
  return sim.value().state_hash();
}

// How far `body` reaches along the unit `direction`.
double reach(const World& world, const Body& body, const Vec3& direction) {
  double most = -std::numeric_limits<double>::infinity();
  for (const ConvexPart& part : world.shape_of(body).parts())
    most = std::max(most, direction.dot(body.pose().apply(part.support(body.q.conjugate() * direction))));
  return most;
}

const Body& body_named(const World& world, const std::string& name) {
  return *std::find_if(world.bodies.begin(), world.bodies.end(), [&](const Body& b) { return b.name == name; });
}

// The inside of a pile's box: its floor, its walls' inner faces and top.
struct Inside {
  double floor, west, east, south, north, top;

  explicit Inside(const World& w)
      : floor(reach(w, body_named(w, "ground"), Vec3::UnitZ())),
        west(reach(w, body_named(w, "wall_west"), Vec3::UnitX())),
        east(-reach(w, body_named(w, "wall_east"), -Vec3::UnitX())),
        south(reach(w, body_named(w, "wall_south"), Vec3::UnitY())),
        north(-reach(w, body_named(w, "wall_north"), -Vec3::UnitY())),
        top(reach(w, body_named(w, "wall_east"), Vec3::UnitZ())) {}

  // The walls' height over the depth the cubes' volume would fill the floor to.
  double wall_over_fill(double cubes_volume) const {
    return (top - floor) / (cubes_volume / ((east - west) * (north - south)));
  }
};

double dynamic_volume(const World& w) {
  double volume = 0;
  for (const Body& b : w.bodies)
    if (b.is_dynamic()) volume += w.shape_of(b).volume();
  return volume;
}

TEST(PileScene, AtAThousandCubesItIsTheBundledPile1000) {
  const Result<Scene> bundled = Scene::load(kPile1000);
  ASSERT_TRUE(bundled.ok()) << bundled.error();
  const Result<Scene> pile = cli::pile_scene(1000);
  ASSERT_TRUE(pile.ok()) << pile.error();
  const World& a = world_of(bundled.value());
  const World& b = world_of(pile.value());
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.settings.gravity, a.settings.gravity);
  EXPECT_EQ(b.settings.frame_time, a.settings.frame_time);
  EXPECT_EQ(b.settings.frames, a.settings.frames);
  ASSERT_EQ(b.materials.size(), a.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(b.materials[i].name, a.materials[i].name);
    EXPECT_EQ(b.materials[i].friction, a.materials[i].friction);
    EXPECT_EQ(b.materials[i].restitution, a.materials[i].restitution);
    EXPECT_EQ(b.materials[i].density, a.materials[i].density);
  }
  ASSERT_EQ(b.shapes.size(), a.shapes.size());
  for (size_t i = 0; i < a.shapes.size(); ++i) {
    ASSERT_EQ(b.shapes[i].parts().size(), a.shapes[i].parts().size());
    for (size_t k = 0; k < a.shapes[i].parts().size(); ++k)
      EXPECT_EQ(b.shapes[i].parts()[k].polyhedron.vertices(), a.shapes[i].parts()[k].polyhedron.vertices()) << i;
  }
  ASSERT_EQ(b.bodies.size(), a.bodies.size());
  for (size_t i = 0; i < a.bodies.size(); ++i) {
    const Body &x = a.bodies[i], &y = b.bodies[i];
    EXPECT_EQ(y.name, x.name) << i;
    EXPECT_EQ(y.kind, x.kind) << x.name;
    EXPECT_EQ(y.shape, x.shape) << x.name;
    EXPECT_EQ(y.material, x.material) << x.name;
    EXPECT_EQ(y.x, x.x) << x.name;
    EXPECT_EQ(y.q.coeffs(), x.q.coeffs()) << x.name;
    EXPECT_EQ(y.color, x.color) << x.name;
    EXPECT_EQ(y.mass, x.mass) << x.name;
  }
  EXPECT_EQ(hash_after(pile.value(), 2), hash_after(bundled.value(), 2));
}

TEST(PileScene, ItsFileAtAThousandCubesIsTheBundledFileByteForByte) {
  EXPECT_TRUE(cli::pile_scene_file(1000) == oba_cli_test::slurp(kPile1000));
}

TEST(PileScene, ItsFileReadsBackAsTheSameScene) {
  const Result<Scene> read = Scene::parse(cli::pile_scene_file(250), ".", "pile-250.json");
  ASSERT_TRUE(read.ok()) << read.error();
  const Result<Scene> pile = cli::pile_scene(250);
  ASSERT_TRUE(pile.ok()) << pile.error();
  EXPECT_EQ(read.value().name(), "pile-250");
  EXPECT_EQ(read.value().body_count(), 255);
  EXPECT_EQ(hash_after(read.value(), 2), hash_after(pile.value(), 2));
}

TEST(PileScene, AtAnySizeItsCubesStartApartInsideTheBox) {
  const Result<Scene> bundled = Scene::load(kPile1000);
  ASSERT_TRUE(bundled.ok()) << bundled.error();
  const World& pile1000 = world_of(bundled.value());
  const double pile1000_walls = Inside(pile1000).wall_over_fill(dynamic_volume(pile1000));
  for (const int cubes : {1, 250, 2000, 10000}) {
    const Result<Scene> pile = cli::pile_scene(cubes);
    ASSERT_TRUE(pile.ok()) << pile.error();
    const World& w = world_of(pile.value());
    EXPECT_EQ(w.name, "pile-" + std::to_string(cubes));
    const Inside inside(w);
    int dynamic = 0;
    for (const Body& b : w.bodies) {
      if (!b.is_dynamic()) continue;
      ++dynamic;
      EXPECT_GT(-reach(w, b, -Vec3::UnitZ()), inside.floor) << b.name;
      EXPECT_GT(-reach(w, b, -Vec3::UnitX()), inside.west) << b.name;
      EXPECT_LT(reach(w, b, Vec3::UnitX()), inside.east) << b.name;
      EXPECT_GT(-reach(w, b, -Vec3::UnitY()), inside.south) << b.name;
      EXPECT_LT(reach(w, b, Vec3::UnitY()), inside.north) << b.name;
    }
    EXPECT_EQ(dynamic, cubes);
    EXPECT_GE(inside.wall_over_fill(dynamic_volume(w)), pile1000_walls * (1 - 1e-12)) << cubes;
    EXPECT_TRUE(scene::start_overlaps(w).empty()) << cubes;
  }
}

TEST(PileScene, TheLargestPileFitsASceneAndASceneFile) {
  const Result<Scene> largest = cli::pile_scene(cli::kMaxPileCubes);
  ASSERT_TRUE(largest.ok()) << largest.error();
  EXPECT_EQ(largest.value().body_count(), kMaxSceneBodies);
  EXPECT_LT(cli::pile_scene_file(cli::kMaxPileCubes).size(), kMaxSceneBytes);
}

}  // namespace
}  // namespace oba
