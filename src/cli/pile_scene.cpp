#include "pile_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "oba/geometry/rotation.h"
#include "oba/world/body.h"
#include "oba/world/definitions.h"
#include "oba/world/material.h"
#include "oba/world/settings.h"

namespace oba::cli {
namespace {

using Json = nlohmann::ordered_json;

// pile-1000's numbers. Lengths are whole millimetres: divided by 1000 they
// give the doubles nearest their decimals, which is what a scene file that
// writes them in decimals reads back as.
constexpr int kRecipeSide = 10;  // cubes a side of its block
constexpr int kRecipeCubes = kRecipeSide * kRecipeSide * kRecipeSide;
constexpr int kCubeHalfMm = 250;
constexpr int kSpacingMm = 650;       // between the centres of neighbouring cubes
constexpr int kLayerShiftMm = 100;    // +x +y in odd layers, -x -y in even ones
constexpr int kLowestLayerMm = 600;   // height of the lowest layer's centres
constexpr int kWidthMarginMm = 700;   // the box's inner width beyond the block's spacings
constexpr int kWallHalfMm = 100;      // half the walls' thickness
constexpr int kGroundBeyondMm = 200;  // how far the ground reaches past the walls
constexpr int kGroundHalfMm = 500;    // half the ground's thickness
constexpr int kWallCmPerLayer = 40;   // 4 m for pile-1000's 10 layers
constexpr int kFrames = 600;
const Vec3 kGravity(0.0, 0.0, -10.0);
constexpr double kFrameTime = 1.0 / 30.0;
const Material kWood{.name = "wood", .friction = 0.3, .restitution = 0.3, .density = 800.0};
const Vec3 kGrey(0.55, 0.55, 0.55);
// A colour a cube, in turn (tools/scenes/generate.mjs's palette).
const Vec3 kPalette[] = {{0.85, 0.33, 0.1}, {0.93, 0.69, 0.13}, {0.47, 0.67, 0.19}, {0.3, 0.75, 0.93},
                         {0.0, 0.45, 0.74}, {0.49, 0.18, 0.56}, {0.64, 0.08, 0.18}, {0.85, 0.55, 0.35}};

double metres(int mm) { return mm / 1000.0; }

// The box's width inside, for a block `side` cubes a side.
int inner_width_mm(int side) { return kSpacingMm * side + kWidthMarginMm; }

struct BoxShape {
  const char* name;
  Vec3 half_extents;
};
// Pile::shapes, in the order of pile-1000's "shapes".
enum ShapeIndex { kCubeShape, kGroundShape, kWallXShape, kWallYShape };

// A cube's turn: whole degrees about an axis, as the scene file writes it.
struct Tilt {
  Vec3 axis = Vec3::UnitZ();
  int degrees = 0;
};

struct PileBody {
  std::string name{};
  BodyKind kind = BodyKind::kDynamic;
  ShapeIndex shape = kCubeShape;
  Vec3 position = Vec3::Zero();
  std::optional<Tilt> tilt{};  // the cubes'
  Vec3 color = Vec3::Zero();
};

// The recipe at a number of cubes: what the scene and its file are made from.
struct Pile {
  std::string name;
  int cubes = 0;
  int side = 0;    // cubes a side of the block
  int layers = 0;  // of side x side cubes, the top one maybe partial
  int width_mm = 0;  // the box's, inside
  int wall_cm = 0;   // the walls' height
  std::vector<BoxShape> shapes;
  std::vector<PileBody> bodies;
};

Pile make_pile(int cubes) {
  Pile p;
  p.name = "pile-" + std::to_string(cubes);
  p.cubes = cubes;
  p.side = 1;
  while (static_cast<long long>(p.side) * p.side * p.side < cubes) ++p.side;
  const int per_layer = p.side * p.side;
  p.layers = (cubes + per_layer - 1) / per_layer;
  p.width_mm = inner_width_mm(p.side);
  // The walls: the taller of 0.4 m a layer and pile-1000's 4 m in proportion
  // to the depth the cubes' volume would fill the floor to; at 1000 cubes
  // both are 4 m, exactly.
  const double fill_ratio = inner_width_mm(kRecipeSide) / static_cast<double>(p.width_mm);
  const double fill_cm =
      kWallCmPerLayer * kRecipeSide * (cubes / static_cast<double>(kRecipeCubes)) * fill_ratio * fill_ratio;
  p.wall_cm = std::max(kWallCmPerLayer * p.layers, static_cast<int>(std::ceil(fill_cm)));

  // The walls of x = const run the whole length, those of y = const end in them.
  const int half = p.width_mm / 2, wall_half_height_mm = 5 * p.wall_cm;
  const int ground_half = half + 2 * kWallHalfMm + kGroundBeyondMm;
  p.shapes = {{"cube", Vec3::Constant(metres(kCubeHalfMm))},
              {"ground", Vec3(metres(ground_half), metres(ground_half), metres(kGroundHalfMm))},
              {"wall_x", Vec3(metres(kWallHalfMm), metres(half + 2 * kWallHalfMm), metres(wall_half_height_mm))},
              {"wall_y", Vec3(metres(half + kWallHalfMm), metres(kWallHalfMm), metres(wall_half_height_mm))}};
  auto add_static = [&p](const char* name, ShapeIndex shape, const Vec3& position) {
    p.bodies.push_back({.name = name, .kind = BodyKind::kStatic, .shape = shape, .position = position, .color = kGrey});
  };
  const double wall = metres(half + kWallHalfMm), wall_z = metres(wall_half_height_mm);
  add_static("ground", kGroundShape, Vec3(0, 0, -metres(kGroundHalfMm)));
  add_static("wall_west", kWallXShape, Vec3(-wall, 0, wall_z));
  add_static("wall_east", kWallXShape, Vec3(wall, 0, wall_z));
  add_static("wall_south", kWallYShape, Vec3(0, -wall, wall_z));
  add_static("wall_north", kWallYShape, Vec3(0, wall, wall_z));

  const int first_mm = -kSpacingMm * (p.side - 1) / 2;  // the block centred on the box
  for (int k = 0; k < cubes; ++k) {
    const int ix = k % p.side, iy = k / p.side % p.side, iz = k / per_layer;
    const int shift = iz % 2 ? kLayerShiftMm : -kLayerShiftMm;
    p.bodies.push_back({.name = "cube" + std::to_string(k),
                        .shape = kCubeShape,
                        .position = Vec3(metres(first_mm + kSpacingMm * ix + shift),
                                         metres(first_mm + kSpacingMm * iy + shift),
                                         metres(kLowestLayerMm + kSpacingMm * iz)),
                        .tilt = Tilt{Vec3(ix + 1, iy + 2, iz + 3), (k * 37) % 11 - 5},
                        .color = kPalette[k % std::size(kPalette)]});
  }
  return p;
}

// "7.2", "4", "9.22": metres to the millimetre, as generate.mjs writes them.
std::string metres_text(int mm) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", metres(mm));
  return buf;
}

std::string description(const Pile& p) {
  const int per_layer = p.side * p.side, top = p.cubes - per_layer * (p.layers - 1);
  std::string block =
      std::to_string(p.side) + " x " + std::to_string(p.side) + " x " + std::to_string(p.layers) + " block";
  if (top < per_layer) block += " whose top layer holds " + std::to_string(top) + " of " + std::to_string(per_layer);
  return "A crowded pile (issue #18): " + std::to_string(p.cubes) + " wooden cubes of 0.5 m in a " + block +
         ", every second layer shifted by 0.1 m and each cube tilted by up to 5 degrees, are dropped from "
         "0.35 m up into a box " +
         metres_text(p.width_mm) + " m wide with walls " + metres_text(10 * p.wall_cm) +
         " m tall, where they pile up and come to rest.";
}

// A number as JavaScript's JSON.stringify writes it: a whole one without a
// decimal point (nlohmann writes 4.0).
Json number(double v) {
  if (v == std::trunc(v) && std::abs(v) < 1e15) return static_cast<long long>(v);
  return v;
}

Json vec(const Vec3& v) { return Json::array({number(v.x()), number(v.y()), number(v.z())}); }

}  // namespace

Result<oba::Scene> pile_scene(int cubes) {
  const Pile p = make_pile(cubes);
  oba::Scene scene;
  scene.set_name(p.name);
  SimulationSettings settings;
  settings.gravity = kGravity;
  settings.frame_time = kFrameTime;
  settings.frames = kFrames;
  if (Status r = scene.set_settings(settings); !r) return r.failure();
  const Result<MaterialId> wood = scene.add_material(kWood);
  if (!wood) return wood.failure();
  std::vector<ShapeId> shapes;
  for (const BoxShape& s : p.shapes) {
    const Result<ShapeId> id = scene.add_shape(ShapeDef::box(s.half_extents));
    if (!id) return id.failure();
    shapes.push_back(id.value());
  }
  for (const PileBody& b : p.bodies) {
    BodyDef def{
        .name = b.name, .kind = b.kind, .shape = shapes[static_cast<size_t>(b.shape)], .material = wood.value()};
    def.pose.position = b.position;
    // As the scene loader reads {"axis": ..., "degrees": ...}.
    if (b.tilt) def.pose.orientation = quat_from_axis_angle(b.tilt->axis, radians_from_degrees(b.tilt->degrees));
    def.color = b.color;
    if (const Result<BodyId> id = scene.add_body(def); !id) return id.failure();
  }
  return scene;
}

std::string pile_scene_file(int cubes) {
  const Pile p = make_pile(cubes);
  Json shapes = Json::array();
  for (const BoxShape& s : p.shapes) {
    shapes.push_back({{"name", s.name}, {"type", "box"}, {"half_extents", vec(s.half_extents)}});
  }
  Json bodies = Json::array();
  for (const PileBody& b : p.bodies) {
    Json body = {{"name", b.name}};
    if (b.kind != BodyKind::kDynamic) body["kind"] = to_string(b.kind);
    body["shape"] = p.shapes[static_cast<size_t>(b.shape)].name;
    body["material"] = kWood.name;
    body["position"] = vec(b.position);
    if (b.tilt) body["orientation"] = {{"axis", vec(b.tilt->axis)}, {"degrees", b.tilt->degrees}};
    body["color"] = vec(b.color);
    bodies.push_back(std::move(body));
  }
  const Json material = {{"name", kWood.name},
                         {"friction", number(kWood.friction)},
                         {"restitution", number(kWood.restitution)},
                         {"density", number(kWood.density)}};
  const Json scene = {{"name", p.name},
                      {"description", description(p)},
                      {"gravity", vec(kGravity)},
                      {"frame_time", number(kFrameTime)},
                      {"frames", kFrames},
                      {"materials", Json::array({material})},
                      {"shapes", std::move(shapes)},
                      {"bodies", std::move(bodies)}};
  return scene.dump(1) + "\n";
}

}  // namespace oba::cli
