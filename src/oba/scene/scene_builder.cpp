#include "oba/scene/scene_builder.h"

#include <climits>
#include <cmath>
#include <numbers>

#include "oba/scene/overlap_validation.h"
#include "oba/scene/scene_loader.h"
#include "oba/scene/shape_builder.h"
#include "oba/scene/value_checks.h"

namespace oba::scene {
namespace {

template <typename T>
bool in_list(Id<T> id, size_t size) {
  return id.valid() && static_cast<size_t>(id.index) < size;
}

}  // namespace

SceneBuilder::SceneBuilder(Diagnostics& diagnostics, std::filesystem::path base_dir)
    : d_(&diagnostics), base_dir_(std::move(base_dir)) {}

SceneBuilder::SceneBuilder(Diagnostics& diagnostics, std::filesystem::path base_dir, World world)
    : d_(&diagnostics), base_dir_(std::move(base_dir)), world_(std::move(world)) {
  for (size_t i = 0; i < world_.bodies.size(); ++i) {
    body_names_.emplace(world_.bodies[i].name, static_cast<int>(i));
    body_pointers_.push_back(child_pointer("/bodies", i));
  }
}

void SceneBuilder::set_settings(const SimulationSettings& s, const std::string& pointer) {
  ValueChecks c(*d_, pointer);
  c.vec3("gravity", s.gravity, Range::kAny);
  c.number("frame_time", s.frame_time, Range::kPositive);
  c.integer("frames", s.frames, 0, INT_MAX);
  const SolverSettings& v = s.solver;
  ValueChecks o(*d_, child_pointer(pointer, "solver"));
  if (v.objective != PositionObjective::kDiameterWeighted && v.objective != PositionObjective::kMassWeighted) {
    o.report("objective", "must be one of diameter, mass");
  }
  o.number("close_distance", v.close_distance, Range::kPositive);
  o.number("slab_width", v.slab_width, Range::kPositive);
  if (o.number("rotation_bound", v.rotation_bound, Range::kPositive) && v.rotation_bound > std::numbers::pi) {
    o.report("rotation_bound", "must be at most π radians, got " + format_number(v.rotation_bound));
  }
  o.number("overlap_tolerance", v.overlap_tolerance, Range::kNonNegative);
  o.number("contact_tolerance", v.contact_tolerance, Range::kPositive);
  o.number("improvement_tolerance", v.improvement_tolerance, Range::kPositive);
  o.integer("max_position_iterations", v.max_position_iterations, 1, 1000000);
  o.integer("acceleration_iterations", v.acceleration_iterations, 1, 1000);
  o.number("restitution_threshold", v.restitution_threshold, Range::kNonNegative);
  if (v.qp_backend != "oba" && v.qp_backend != "clp") {
    o.report("qp_backend", "must be one of oba, clp, got \"" + v.qp_backend + "\"");
  }
  ValueChecks h(*d_, o.pointer("hybrid"));
  h.integer("c_max", v.hybrid_max_collisions, 0, 1000000);
  h.number("v_min", v.hybrid_min_velocity, Range::kNonNegative);
  ValueChecks z(*d_, o.pointer("sleep"));
  z.number("linear_speed", v.sleep.linear_speed, Range::kNonNegative);
  z.number("angular_speed", v.sleep.angular_speed, Range::kNonNegative);
  z.integer("frames", v.sleep.frames, 1, 1000000);
  o.integer("threads", v.threads, 0, 1024);
  if (c.ok() && o.ok() && h.ok() && z.ok()) world_.settings = s;
}

MaterialId SceneBuilder::add_material(const Material& m, const std::string& pointer) {
  ValueChecks c(*d_, pointer);
  c.number("friction", m.friction, Range::kNonNegative);
  c.number("restitution", m.restitution, Range::kUnit);
  c.number("density", m.density, Range::kPositive);
  if (!c.ok()) return {};
  world_.materials.push_back(m);
  return MaterialId{static_cast<int>(world_.materials.size()) - 1};
}

ShapeId SceneBuilder::add_shape(const ShapeDef& def, const std::string& pointer,
                                std::span<const std::string> part_pointers) {
  std::optional<Shape> shape = build_shape(def, pointer, part_pointers, base_dir_, *d_);
  if (!shape) return {};
  world_.shapes.push_back(std::move(*shape));
  return ShapeId{static_cast<int>(world_.shapes.size()) - 1};
}

PathId SceneBuilder::add_path(const PathDef& given, const std::string& pointer) {
  ValueChecks c(*d_, pointer);
  PathDef def = given;
  bool ok = c.report(def.keys.empty() ? "keyframes" : "", def.keys.empty() ? "a path needs at least one keyframe" : "");
  if (def.interpolation != Interpolation::kLinear && def.interpolation != Interpolation::kCatmullRom) {
    ok = c.report("interpolation", "must be one of linear, catmull-rom");
  }
  for (size_t i = 0; i < def.keys.size(); ++i) {
    ValueChecks k(*d_, child_pointer(c.pointer("keyframes"), i));
    Keyframe& key = def.keys[i];
    if (k.number("time", key.time, Range::kAny) && i > 0 && !(key.time > def.keys[i - 1].time)) {
      k.report("time", "keyframe times must increase: got " + format_number(key.time) + " after " +
                           format_number(def.keys[i - 1].time));
    }
    if (const std::optional<Pose> pose = k.pose(key.pose)) key.pose = *pose;
    ok = k.ok() && ok;
  }
  if (!ok) return {};
  paths_.push_back(std::move(def));
  return PathId{static_cast<int>(paths_.size()) - 1};
}

bool SceneBuilder::accept_body(BodyDef& def, const std::string& pointer) {
  ValueChecks c(*d_, pointer);
  if (world_.bodies.size() >= static_cast<size_t>(kMaxSceneBodies)) {
    return c.report("", "the scene would have more than " + std::to_string(kMaxSceneBodies) + " bodies");
  }
  if (!in_list(def.shape, world_.shapes.size())) c.report("shape", "names no shape of the scene");
  if (!in_list(def.material, world_.materials.size())) c.report("material", "names no material of the scene");
  c.vec3("color", def.color, Range::kUnit);
  if (const std::optional<Pose> pose = c.pose(def.pose)) def.pose = *pose;
  c.vec3("velocity", def.velocity, Range::kSpeed);
  c.vec3("angular_velocity", def.angular_velocity, Range::kSpeed);
  const bool moving = !def.velocity.isZero(0.0) || !def.angular_velocity.isZero(0.0);
  switch (def.kind) {
    case BodyKind::kDynamic:
    case BodyKind::kStatic:
      if (def.path.valid()) c.report("path", "only an animated body follows a path (set \"kind\": \"animated\")");
      if (def.kind == BodyKind::kStatic && !def.velocity.isZero(0.0)) {
        c.report("velocity", "a static body never moves: it cannot have a velocity");
      }
      if (def.kind == BodyKind::kStatic && !def.angular_velocity.isZero(0.0)) {
        c.report("angular_velocity", "a static body never moves: it cannot have an angular velocity");
      }
      break;
    case BodyKind::kAnimated:
      if (!in_list(def.path, paths_.size())) {
        c.report(def.path.valid() ? "path" : "", def.path.valid() ? "names no path of the scene"
                                                                   : "an animated body needs a 'path'");
      }
      if (moving || !def.pose.position.isZero(0.0) || def.pose.orientation.coeffs() != Quat::Identity().coeffs()) {
        c.report("", "an animated body takes its pose and velocity from its path");
      }
      break;
    default:
      c.report("kind", "must be one of dynamic, static, animated");
  }
  if (body_names_.contains(def.name)) c.report("name", "duplicate body name '" + def.name + "'");
  return c.ok();
}

// Sets the state from the pose of the shape's own frame: the body's x is
// its centre of mass, x = x_user + R c with c the centre in the user frame.
void SceneBuilder::place(Body& body, const BodyDef& def) {
  const Vec3 com = world_.shape_of(body).center_of_mass();
  world_.assign_mass(body);
  if (body.kind == BodyKind::kAnimated) {
    // The path of the centre of mass: each key moved by R_key c.
    const PathDef& source = paths_[static_cast<size_t>(def.path.index)];
    std::vector<Keyframe> keys = source.keys;
    for (Keyframe& key : keys) key.pose.position += key.pose.orientation * com;
    body.path = static_cast<int>(world_.paths.size());
    world_.paths.emplace_back(std::move(keys), source.interpolation);
    const PathSample start = world_.paths.back().sample(0.0);
    body.x = start.pose.position;
    body.q = start.pose.orientation;
    body.kinematic_v = start.velocity;
    body.kinematic_omega = start.angular_velocity;
    return;
  }
  body.q = def.pose.orientation;
  body.x = def.pose.position + body.q * com;
  if (body.is_dynamic()) {
    // Momenta of section 2.1: p = m v, l = I_world ω with I_world = R I Rᵀ.
    body.p = body.mass * def.velocity;
    body.l = body.inertia_world() * def.angular_velocity;
  }
}

BodyId SceneBuilder::add_body(const BodyDef& given, const std::string& pointer) {
  BodyDef def = given;
  if (def.name.empty()) def.name = "body" + std::to_string(world_.bodies.size());
  if (!accept_body(def, pointer)) return {};
  Body body;
  body.name = def.name;
  body.kind = def.kind;
  body.shape = def.shape.index;
  body.material = def.material.index;
  body.color = def.color;
  place(body, def);
  if (body.is_dynamic()) {
    if (!(body.mass > 0.0) || !std::isfinite(body.mass) || !body.inv_inertia.allFinite() ||
        !body.inertia.allFinite()) {
      d_->error(pointer, "mass must be positive and finite, got " + format_number(body.mass) +
                            " (density × volume of the shape; check both)");
      return {};
    }
    if (!body.p.allFinite() || !body.l.allFinite() || !body.x.allFinite()) {
      d_->error(pointer, "its momentum or position overflows: velocity or position is too large");
      return {};
    }
  }
  const BodyId id{static_cast<int>(world_.bodies.size())};
  body_names_.emplace(body.name, id.index);
  world_.bodies.push_back(std::move(body));
  body_pointers_.push_back(pointer);
  return id;
}

JointId SceneBuilder::add_joint(const JointDef& def, const std::string& pointer) {
  ValueChecks c(*d_, pointer);
  const size_t n = world_.bodies.size();
  if (!in_list(def.a, n)) c.report("bodies", "its first body names no body of the scene");
  if (def.b.valid() && !in_list(def.b, n)) c.report("bodies", "its second body names no body of the scene");
  c.vec3("point", def.point, Range::kCoordinate);
  if (!c.ok()) return {};
  if (def.a == def.b) {
    c.report("bodies", "a joint links two different bodies");
    return {};
  }
  const Body& a = world_.bodies[static_cast<size_t>(def.a.index)];
  const Body* b = def.b.valid() ? &world_.bodies[static_cast<size_t>(def.b.index)] : nullptr;
  if (!a.is_dynamic() && (b == nullptr || !b->is_dynamic())) {
    c.report("bodies", "a joint needs at least one dynamic body");
    return {};
  }
  // The common point in each body's coordinates (section 3.3): q_body = Rᵀ (q - x).
  Joint joint;
  joint.body_a = def.a.index;
  joint.anchor_a = a.pose().apply_inverse(def.point);
  if (b != nullptr) {
    joint.body_b = def.b.index;
    joint.anchor_b = b->pose().apply_inverse(def.point);
  } else {
    joint.anchor_b = def.point;
  }
  world_.joints.push_back(joint);
  return JointId{static_cast<int>(world_.joints.size()) - 1};
}

void SceneBuilder::add_blast(const BlastEvent& e, const std::string& pointer) {
  ValueChecks c(*d_, pointer);
  c.integer("frame", e.frame, 0, INT_MAX);
  c.vec3("center", e.center, Range::kCoordinate);
  c.number("radius", e.radius, Range::kPositive);
  c.number("impulse", e.impulse, Range::kNonNegative);
  if (c.ok()) world_.events.push_back(e);
}

std::optional<BodyId> SceneBuilder::find_body(const std::string& name) const {
  const auto it = body_names_.find(name);
  if (it == body_names_.end()) return std::nullopt;
  return BodyId{it->second};
}

std::optional<World> SceneBuilder::finish() const {
  // Only a world that is otherwise valid is worth the collision check.
  if (d_->empty()) validate_world_overlaps(world_, body_pointers_, *d_);
  if (!d_->empty()) return std::nullopt;
  return world_;
}

}  // namespace oba::scene
