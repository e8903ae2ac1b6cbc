// A program that embeds oba: builds a small pile in code (the scene of
// pile.json), simulates it, prints every body's final pose and the state
// hash, and records what `oba run` writes (animation.glb, trajectory.csv,
// stats.csv) into the folder given (default pile_out).
//
// Numbers are printed with 17 significant digits, which read back to the
// same doubles: scripts/package_test.sh checks them against the last frame of
// `oba run pile.json`'s trajectory.csv, and the hash against `oba run --hash`.
#include <oba/oba.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

// The value of a call that fails only on bad input; else prints why and exits.
template <typename T>
T must(oba::Result<T> result) {
  if (!result) {
    std::fprintf(stderr, "pile: %s\n", result.error().c_str());
    std::exit(1);
  }
  return std::move(result).value();
}

int main(int argc, char** argv) {
  const char* out = argc > 1 ? argv[1] : "pile_out";
  oba::Scene scene;
  scene.set_name("pile");
  oba::SimulationSettings settings = scene.settings();
  settings.frames = 60;
  must(scene.set_settings(settings));

  const oba::MaterialId stone = must(scene.add_material({.name = "stone", .friction = 0.6, .restitution = 0.1}));
  const oba::MaterialId wood = must(scene.add_material({.name = "wood", .friction = 0.5}));
  const oba::ShapeId slab = must(scene.add_shape(oba::ShapeDef::box({1.0, 1.0, 0.05})));
  const oba::ShapeId cube = must(scene.add_shape(oba::ShapeDef::box({0.05, 0.05, 0.05})));

  oba::BodyDef floor{.name = "floor", .kind = oba::BodyKind::kStatic, .shape = slab, .material = stone};
  floor.pose.position = {0.0, 0.0, -0.05};
  floor.color = {0.5, 0.5, 0.5};
  must(scene.add_body(floor));
  // Two layers of 2 x 2 cubes, dropped; the upper one spins and is shifted
  // so that its cubes straddle the lower ones, and those at the edge tip off.
  // Every number is a sum of powers of two, so pile.json has them exactly.
  for (int i = 0; i < 8; ++i) {
    const int layer = i / 4;
    oba::BodyDef body{.name = "cube" + std::to_string(i), .shape = cube, .material = wood};
    body.pose.position = {0.125 * (i % 2) - 0.0625 + 0.0625 * layer, 0.125 * (i / 2 % 2) - 0.0625 + 0.03125 * layer,
                          0.0625 + 0.1875 * layer};
    body.angular_velocity = {0.0, 0.0, 0.5 * layer};
    body.color = {0.75, 0.5, 0.25};
    must(scene.add_body(body));
  }

  oba::Simulation sim = must(oba::Simulation::create(scene));
  must(sim.record(out));
  must(sim.step(settings.frames));
  must(sim.write_animation());

  std::printf("oba %s, frame %d\nbody x y z qw qx qy qz\n", oba::version(), sim.frame());
  const std::vector<oba::BodyState> bodies = sim.bodies();
  for (int i = 0; i < static_cast<int>(bodies.size()); ++i) {
    const oba::BodyState& b = bodies[static_cast<size_t>(i)];
    std::printf("%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", sim.body_name(oba::BodyId{i}).c_str(),
                b.position.x(), b.position.y(), b.position.z(), b.orientation.w(), b.orientation.x(),
                b.orientation.y(), b.orientation.z());
  }
  std::printf("state_hash %" PRIu64 "\n", sim.state_hash());
  return 0;
}
