#include "oba/scene/scene_loader.h"

#include <climits>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <optional>
#include <system_error>

#include "oba/scene/diagnostics.h"
#include "oba/scene/field_reader.h"
#include "oba/scene/json_document.h"
#include "oba/scene/scene_builder.h"
#include "oba/scene/shape_reader.h"

namespace oba {
namespace {

using scene::check_array;
using scene::child_pointer;
using scene::Diagnostics;
using scene::Json;
using scene::ObjectReader;
using scene::Range;

// Names of one kind (materials, shapes, paths, bodies) and where each was
// defined. An entry that was named but failed to load keeps index -1, so
// that references to it do not add a second, misleading "no such name".
class NameTable {
 public:
  explicit NameTable(std::string kind) : kind_(std::move(kind)) {}

  // Records `name` for `index`; false (reported) when it is empty or taken.
  bool define(const std::optional<std::string>& name, int index, const std::string& pointer, Diagnostics& d) {
    if (!name) return false;
    if (name->empty()) {
      d.error(child_pointer(pointer, "name"), "must not be empty");
      return false;
    }
    const auto [it, inserted] = entries_.emplace(*name, Entry{index, pointer});
    if (!inserted) {
      d.error(child_pointer(pointer, "name"),
              "duplicate " + kind_ + " name '" + *name + "' (first defined at " + it->second.pointer + ")");
      it->second.index = -1;
    }
    return inserted;
  }

  // Marks `name`, defined earlier, as an entry that failed to load.
  void invalidate(const std::string& name) { entries_.at(name).index = -1; }

  // The index of the entry `reference` names, or nothing (reported unless
  // the entry exists but was invalid, which is reported where it is defined).
  std::optional<int> find(const Json& reference, const std::string& pointer, Diagnostics& d) const {
    const std::optional<std::string> name = scene::read_string(reference, pointer, d);
    if (!name) return std::nullopt;
    const auto it = entries_.find(*name);
    if (it == entries_.end()) {
      d.error(pointer, "no " + kind_ + " named '" + *name + "' (" + known() + ")");
      return std::nullopt;
    }
    if (it->second.index < 0) return std::nullopt;
    return it->second.index;
  }

 private:
  struct Entry {
    int index;
    std::string pointer;
  };

  std::string known() const {
    if (entries_.empty()) return "none is defined";
    std::string list = "defined: ";
    int shown = 0;
    for (const auto& [name, entry] : entries_) {
      if (shown == 8) return list + ", …";
      list += (shown++ > 0 ? ", " : "") + name;
    }
    return list;
  }

  std::string kind_;
  std::map<std::string, Entry> entries_;
};

// SplitMix64: a tiny, portable generator, so that the jitter of generated
// copies is the same on every machine and standard library.
double jitter_unit(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed * 0x9e3779b97f4a7c15ull + stream * 0xbf58476d1ce4e5b9ull + 0x94d049bb133111ebull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;  // uniform in [-1, 1)
}

// A "bodies" entry: one body, or the template of an array of copies.
struct BodyEntry {
  std::string name;
  BodyKind kind = BodyKind::kDynamic;
  int shape = -1, material = -1, path = -1;
  Vec3 color = Vec3(0.8, 0.8, 0.8);
  Pose pose;  // of the shape's own frame
  Vec3 velocity = Vec3::Zero(), angular_velocity = Vec3::Zero();
  std::array<int, 3> count = {1, 1, 1};
  Vec3 spacing = Vec3::Zero();
  double jitter_position = 0.0, jitter_radians = 0.0;
  std::uint64_t seed = 0;
};

class SceneReader {
 public:
  SceneReader(Diagnostics& d, std::filesystem::path base_dir) : d_(d), builder_(d, std::move(base_dir)) {}

  std::optional<World> read(const Json& root, const std::string& default_name) {
    const ObjectReader r(root, "", d_,
                         {"name", "description", "gravity", "frame_time", "frames", "solver", "materials", "shapes",
                          "paths", "bodies", "joints", "events"});
    if (!r.is_object()) return std::nullopt;
    World& world = builder_.world();
    world.name = default_name;
    if (const Json* name = r.get("name")) world.name = scene::read_string(*name, r.pointer("name"), d_).value_or("");
    if (const Json* text = r.get("description")) (void)scene::read_string(*text, r.pointer("description"), d_);
    read_settings(r);
    for_each(r, "materials", false, [&](const Json& v, const std::string& p) { read_material(v, p); });
    for_each(r, "shapes", false, [&](const Json& v, const std::string& p) { read_shape(v, p); });
    for_each(r, "paths", false, [&](const Json& v, const std::string& p) { read_path(v, p); });
    if (for_each(r, "bodies", true, [&](const Json& v, const std::string& p) { read_body(v, p); }) == 0 &&
        r.has("bodies") && r.get("bodies")->is_array()) {
      d_.error(r.pointer("bodies"), "a scene needs at least one body");
    }
    for_each(r, "joints", false, [&](const Json& v, const std::string& p) { read_joint(v, p); });
    for_each(r, "events", false, [&](const Json& v, const std::string& p) { read_event(v, p); });
    return builder_.finish();
  }

 private:
  // Calls `read` on each element of the array `key`; returns how many.
  template <typename F>
  size_t for_each(const ObjectReader& r, std::string_view key, bool required, F read) {
    const Json* list = r.get(key, required);
    if (list == nullptr || !check_array(*list, r.pointer(key), d_)) return 0;
    for (size_t i = 0; i < list->size(); ++i) read((*list)[i], child_pointer(r.pointer(key), i));
    return list->size();
  }

  void read_settings(const ObjectReader& r) {
    SimulationSettings s;
    s.gravity = r.vec3_or("gravity", s.gravity, Range::kAny);
    s.frame_time = r.number_or("frame_time", s.frame_time, Range::kPositive);
    s.frames = r.int_or("frames", s.frames, 0, INT_MAX);
    if (const Json* solver = r.get("solver")) read_solver(*solver, r.pointer("solver"), s.solver);
    builder_.set_settings(s, "");
  }

  void read_solver(const Json& solver, const std::string& pointer, SolverSettings& v) {
    const ObjectReader o(solver, pointer, d_,
                         {"objective", "close_distance", "slab_width", "rotation_bound", "overlap_tolerance",
                          "contact_tolerance", "improvement_tolerance", "max_position_iterations",
                          "acceleration_iterations", "restitution_threshold", "qp_backend", "hybrid", "look_ahead",
                          "active_set_guess", "warm_start_frames", "sleep", "threads"});
    if (const std::optional<int> objective = o.choice("objective", {"diameter", "mass"}, false)) {
      v.objective = *objective == 0 ? PositionObjective::kDiameterWeighted : PositionObjective::kMassWeighted;
    }
    v.close_distance = o.number_or("close_distance", v.close_distance, Range::kPositive);
    v.slab_width = o.number_or("slab_width", v.slab_width, Range::kPositive);
    v.rotation_bound = o.number_or("rotation_bound", v.rotation_bound, Range::kPositive);
    v.look_ahead = o.bool_or("look_ahead", v.look_ahead);
    v.active_set_guess = o.bool_or("active_set_guess", v.active_set_guess);
    v.warm_start_frames = o.bool_or("warm_start_frames", v.warm_start_frames);
    v.overlap_tolerance = o.number_or("overlap_tolerance", v.overlap_tolerance, Range::kNonNegative);
    v.contact_tolerance = o.number_or("contact_tolerance", v.contact_tolerance, Range::kPositive);
    v.improvement_tolerance = o.number_or("improvement_tolerance", v.improvement_tolerance, Range::kPositive);
    v.max_position_iterations = o.int_or("max_position_iterations", v.max_position_iterations, 1, 1000000);
    v.acceleration_iterations = o.int_or("acceleration_iterations", v.acceleration_iterations, 1, 1000);
    v.restitution_threshold = o.number_or("restitution_threshold", v.restitution_threshold, Range::kNonNegative);
    if (const std::optional<int> backend = o.choice("qp_backend", {"oba", "clp"}, false)) {
      v.qp_backend = *backend == 0 ? "oba" : "clp";
    }
    if (const Json* hybrid = o.get("hybrid")) {
      const ObjectReader h(*hybrid, o.pointer("hybrid"), d_, {"c_max", "v_min"});
      v.hybrid_max_collisions = h.int_or("c_max", v.hybrid_max_collisions, 0, 1000000);
      v.hybrid_min_velocity = h.number_or("v_min", v.hybrid_min_velocity, Range::kNonNegative);
    }
    if (const Json* sleep = o.get("sleep")) {
      const ObjectReader z(*sleep, o.pointer("sleep"), d_, {"enabled", "linear_speed", "angular_speed", "frames"});
      SleepSettings& w = v.sleep;
      w.enabled = z.bool_or("enabled", w.enabled);
      w.linear_speed = z.number_or("linear_speed", w.linear_speed, Range::kNonNegative);
      w.angular_speed = z.number_or("angular_speed", w.angular_speed, Range::kNonNegative);
      w.frames = z.int_or("frames", w.frames, 1, 1000000);
    }
    v.threads = o.int_or("threads", v.threads, 0, 1024);
  }

  void read_material(const Json& value, const std::string& pointer) {
    const ObjectReader r(value, pointer, d_, {"name", "friction", "restitution", "density"});
    Material m;
    const std::optional<std::string> name = r.string("name");
    m.friction = r.number_or("friction", m.friction, Range::kNonNegative);
    m.restitution = r.number_or("restitution", m.restitution, Range::kUnit);
    m.density = r.number_or("density", m.density, Range::kPositive);
    m.name = name.value_or("");
    materials_.define(name, builder_.add_material(m, pointer).index, pointer, d_);
  }

  void read_shape(const Json& value, const std::string& pointer) {
    const scene::ShapeEntry entry = scene::read_shape(value, pointer, d_);
    const ShapeId id = entry.def ? builder_.add_shape(*entry.def, pointer, entry.part_pointers) : ShapeId{};
    shapes_.define(entry.name, id.index, pointer, d_);
  }

  void read_path(const Json& value, const std::string& pointer) {
    const ObjectReader r(value, pointer, d_, {"name", "interpolation", "keyframes"});
    const std::optional<std::string> name = r.string("name");
    PathDef path;
    if (const std::optional<int> i = r.choice("interpolation", {"linear", "catmull-rom"}, false)) {
      path.interpolation = *i == 0 ? Interpolation::kLinear : Interpolation::kCatmullRom;
    }
    const size_t before = d_.count();
    const Json* keys = r.get("keyframes", true);
    if (keys != nullptr && check_array(*keys, r.pointer("keyframes"), d_)) {
      if (keys->empty()) d_.error(r.pointer("keyframes"), "a path needs at least one keyframe");
      for (size_t i = 0; i < keys->size(); ++i) {
        const ObjectReader k((*keys)[i], child_pointer(r.pointer("keyframes"), i), d_,
                             {"time", "position", "orientation"});
        const std::optional<double> time = k.number("time", Range::kAny);
        const std::optional<Vec3> position = k.vec3("position", Range::kCoordinate);
        const Quat orientation = k.orientation_or("orientation", Quat::Identity());
        path.keys.push_back(Keyframe{time.value_or(0.0), Pose{position.value_or(Vec3::Zero()), orientation}});
      }
    }
    // The builder checks the keys' order and the rest.
    const PathId id = d_.count() == before ? builder_.add_path(path, pointer) : PathId{};
    paths_.define(name, id.index, pointer, d_);
  }

  void read_body(const Json& value, const std::string& pointer) {
    const ObjectReader r(value, pointer, d_,
                         {"name", "shape", "material", "kind", "position", "orientation", "velocity",
                          "angular_velocity", "color", "path", "array"});
    if (!r.is_object()) return;
    const size_t before = d_.count();
    BodyEntry b;
    const std::optional<std::string> name = r.string("name");
    if (const std::optional<int> kind = r.choice("kind", {"dynamic", "static", "animated"}, false)) {
      b.kind = static_cast<BodyKind>(*kind);
    }
    const std::optional<int> shape = lookup(r, "shape", shapes_);
    const std::optional<int> material = lookup(r, "material", materials_);
    b.color = r.vec3_or("color", b.color, Range::kUnit);
    b.pose.position = r.vec3_or("position", Vec3::Zero(), Range::kCoordinate);
    b.pose.orientation = r.orientation_or("orientation", Quat::Identity());
    b.velocity = r.vec3_or("velocity", Vec3::Zero(), Range::kSpeed);
    b.angular_velocity = r.vec3_or("angular_velocity", Vec3::Zero(), Range::kSpeed);

    // What each kind of body may not have, and why.
    const auto refuse = [&](std::string_view key, const std::string& why) {
      if (r.has(key)) d_.error(r.pointer(key), why);
    };
    std::optional<int> path;
    switch (b.kind) {
      case BodyKind::kDynamic:
        refuse("path", "only an animated body follows a path (set \"kind\": \"animated\")");
        break;
      case BodyKind::kStatic:
        refuse("velocity", "a static body never moves: it cannot have a velocity");
        refuse("angular_velocity", "a static body never moves: it cannot have an angular velocity");
        refuse("path", "only an animated body follows a path (set \"kind\": \"animated\")");
        break;
      case BodyKind::kAnimated:
        for (std::string_view key : {"position", "orientation", "velocity", "angular_velocity"}) {
          refuse(key, "an animated body takes its pose and velocity from its path");
        }
        refuse("array", "an animated body cannot be copied by an array (each follows its own path)");
        if (!r.has("path")) d_.error(pointer, "an animated body needs a 'path'");
        path = lookup(r, "path", paths_);
        break;
    }
    if (const Json* array = r.get("array")) read_array(*array, r.pointer("array"), b);

    long long copies = 1;
    for (int n : b.count) copies *= n;
    if (name && static_cast<long long>(builder_.world().bodies.size()) + copies > kMaxSceneBodies) {
      d_.error(r.has("array") ? r.pointer("array") : pointer,
               "the scene would have more than " + std::to_string(kMaxSceneBodies) + " bodies");
      return;
    }
    // A reference to an entry that failed to load is reported there, not
    // here, so a missing index also means the body cannot be built.
    const bool path_ok = b.kind != BodyKind::kAnimated || path.has_value();
    if (!name || !shape || !material || !path_ok || d_.count() != before) {
      // Named all the same, so that joints on them add no "no such body";
      // one clash is enough to report.
      for (long long i = 0; i < copies && name; ++i) {
        if (!bodies_.define(copies == 1 ? *name : *name + "[" + std::to_string(i) + "]", -1, pointer, d_)) break;
      }
      return;
    }
    b.name = *name;
    b.shape = *shape;
    b.material = *material;
    if (path) b.path = *path;
    add_bodies(b, pointer);
  }

  std::optional<int> lookup(const ObjectReader& r, std::string_view key, const NameTable& names) {
    const Json* ref = r.get(key, key != "path");
    if (ref == nullptr) return std::nullopt;
    return names.find(*ref, r.pointer(key), d_);
  }

  void read_array(const Json& value, const std::string& pointer, BodyEntry& b) {
    const ObjectReader a(value, pointer, d_, {"count", "spacing", "jitter"});
    if (const Json* count = a.get("count", true)) {
      if (!count->is_array() || count->size() != 3) {
        d_.error(a.pointer("count"), "must be an array of 3 integers [nx, ny, nz], got " + scene::describe(*count));
      } else {
        for (size_t i = 0; i < 3; ++i) {
          b.count[i] = scene::read_int((*count)[i], child_pointer(a.pointer("count"), i), 1, kMaxSceneBodies, d_)
                           .value_or(1);
        }
      }
    }
    if (const std::optional<Vec3> spacing = a.vec3("spacing", Range::kCoordinate)) b.spacing = *spacing;
    if (const Json* jitter = a.get("jitter")) {
      const ObjectReader j(*jitter, a.pointer("jitter"), d_, {"position", "degrees", "seed"});
      b.jitter_position = j.number_or("position", 0.0, Range::kNonNegative);
      b.jitter_radians = j.number_or("degrees", 0.0, Range::kNonNegative) * std::numbers::pi / 180.0;
      b.seed = static_cast<std::uint64_t>(j.int_or("seed", 0, 0, INT_MAX));
    }
  }

  // The bodies of one entry: its copies, each placed and set moving.
  void add_bodies(const BodyEntry& b, const std::string& pointer) {
    const bool single = b.count[0] * b.count[1] * b.count[2] == 1;
    BodyDef def;
    def.kind = b.kind;
    def.shape = ShapeId{b.shape};
    def.material = MaterialId{b.material};
    def.path = PathId{b.path};
    def.color = b.color;
    if (b.kind == BodyKind::kDynamic) {
      def.velocity = b.velocity;
      def.angular_velocity = b.angular_velocity;
    }
    int copy = 0;
    for (int k = 0; k < b.count[2]; ++k) {
      for (int j = 0; j < b.count[1]; ++j) {
        for (int i = 0; i < b.count[0]; ++i, ++copy) {
          def.name = single ? b.name : b.name + "[" + std::to_string(copy) + "]";
          if (b.kind != BodyKind::kAnimated) def.pose = copy_pose(b, copy, Vec3(i, j, k));
          if (def.pose.position.cwiseAbs().maxCoeff() > scene::kMaxLength) {
            d_.error(child_pointer(pointer, "array"), "copy " + def.name + " would lie beyond ±1e6 m");
            return;
          }
          const int index = static_cast<int>(builder_.world().bodies.size());
          if (!bodies_.define(def.name, index, pointer, d_)) return;  // one clash is enough to report
          if (!builder_.add_body(def, pointer).valid()) {
            bodies_.invalidate(def.name);
            return;
          }
        }
      }
    }
  }

  // The pose of the shape's own frame of copy `copy` at `cell` of an array.
  static Pose copy_pose(const BodyEntry& b, int copy, const Vec3& cell) {
    Pose pose = b.pose;
    pose.position += cell.cwiseProduct(b.spacing);
    if (b.jitter_position > 0.0 || b.jitter_radians > 0.0) {
      const std::uint64_t stream = static_cast<std::uint64_t>(copy) * 8;
      const Vec3 offset(jitter_unit(b.seed, stream), jitter_unit(b.seed, stream + 1), jitter_unit(b.seed, stream + 2));
      Vec3 axis(jitter_unit(b.seed, stream + 3), jitter_unit(b.seed, stream + 4), jitter_unit(b.seed, stream + 5));
      axis = axis.norm() > 1e-3 ? Vec3(axis.normalized()) : Vec3::UnitZ();
      const double angle = b.jitter_radians * jitter_unit(b.seed, stream + 6);
      pose.position += b.jitter_position * offset;
      pose.orientation = (Quat(Eigen::AngleAxisd(angle, axis)) * pose.orientation).normalized();
    }
    return pose;
  }

  void read_joint(const Json& value, const std::string& pointer) {
    const ObjectReader r(value, pointer, d_, {"bodies", "point"});
    const std::optional<Vec3> point = r.vec3("point", Range::kCoordinate);
    const Json* list = r.get("bodies", true);
    if (list == nullptr) return;
    if (!list->is_array() || list->empty() || list->size() > 2) {
      d_.error(r.pointer("bodies"), "must be an array of one body name (jointed to the world) or two, got " +
                                        scene::describe(*list));
      return;
    }
    std::array<std::optional<int>, 2> ends;
    for (size_t i = 0; i < list->size(); ++i) {
      ends[i] = bodies_.find((*list)[i], child_pointer(r.pointer("bodies"), i), d_);
    }
    if (!point || !ends[0] || (list->size() == 2 && !ends[1])) return;
    builder_.add_joint(JointDef{BodyId{*ends[0]}, BodyId{ends[1].value_or(-1)}, *point}, pointer);
  }

  void read_event(const Json& value, const std::string& pointer) {
    const ObjectReader r(value, pointer, d_, {"type", "frame", "center", "radius", "impulse"});
    const std::optional<int> type = r.choice("type", {"blast"}, true);
    const std::optional<int> frame = r.integer("frame", 0, INT_MAX);
    const std::optional<Vec3> center = r.vec3("center", Range::kCoordinate);
    const std::optional<double> radius = r.number("radius", Range::kPositive);
    const std::optional<double> impulse = r.number("impulse", Range::kNonNegative);
    if (!type || !frame || !center || !radius || !impulse) return;
    builder_.add_blast(BlastEvent{*frame, *center, *radius, *impulse}, pointer);
  }

  Diagnostics& d_;
  scene::SceneBuilder builder_;
  NameTable materials_{"material"}, shapes_{"shape"}, paths_{"path"}, bodies_{"body"};
};

// Reads `json` into a world, or nothing with the problems in `d`.
std::optional<World> read_scene(std::string_view json, const std::filesystem::path& base_dir, Diagnostics& d,
                                const std::string& display_name) {
  const std::optional<Json> root = scene::parse_json(json, d);
  if (!root || !d.empty()) return std::nullopt;
  SceneReader reader(d, base_dir);
  return reader.read(*root, std::filesystem::path(display_name).stem().string());
}

}  // namespace

Result<LoadedScene> read_scene_text(std::string_view json, const std::filesystem::path& base_dir,
                                    const std::string& display_name) {
  Diagnostics d(display_name);
  std::optional<World> world = read_scene(json, base_dir, d, display_name);
  if (!world) return d.to_error();
  return LoadedScene{std::move(*world), d.warnings()};
}

SceneCheck check_scene_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  Diagnostics d(name);
  SceneCheck check;
  std::error_code ec;
  std::uintmax_t size = 0;
  if (!std::filesystem::is_regular_file(path, ec)) {
    d.error_in_file(std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  } else if (size = std::filesystem::file_size(path, ec); ec) {
    d.error_in_file("cannot read its size: " + ec.message());
  } else if (size > kMaxSceneBytes) {
    d.error_in_file(std::to_string(size) + " bytes is more than the " + std::to_string(kMaxSceneBytes >> 20) +
                    " MiB a scene file may have (large meshes belong in OBJ or STL files)");
  } else if (std::ifstream in(path, std::ios::binary); !in) {
    d.error_in_file("cannot be opened");
  } else {
    check.text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) {
      d.error_in_file("read error");
      check.text.clear();
    } else {
      check.world = read_scene(check.text, path.parent_path(), d, name);
    }
  }
  check.errors = d.problems();
  check.warnings = d.warnings();
  check.message = d.message();
  return check;
}

Result<LoadedScene> read_scene_file(const std::filesystem::path& path) {
  SceneCheck check = check_scene_file(path);
  if (!check.world) return scene::error_of(check.message, check.errors);
  return LoadedScene{std::move(*check.world), std::move(check.warnings)};
}

namespace {

Result<World> world_of(Result<LoadedScene> loaded) {
  if (!loaded) return loaded.failure();
  return std::move(loaded).value().world;
}

}  // namespace

Result<World> load_scene_file(const std::filesystem::path& path) { return world_of(read_scene_file(path)); }

Result<World> load_scene_text(std::string_view json, const std::filesystem::path& base_dir,
                              const std::string& display_name) {
  return world_of(read_scene_text(json, base_dir, display_name));
}

}  // namespace oba
