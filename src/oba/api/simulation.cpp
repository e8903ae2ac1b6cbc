#include "oba/api/simulation.h"

#include <exception>

#include "oba/api/scene_impl.h"
#include "oba/api/simulation_impl.h"
#include "oba/world/state_hash.h"

namespace oba {
namespace {

// A path given for a file to be written: not empty.
Status check_path(const std::filesystem::path& path, const char* what) {
  if (path.empty()) return Error{std::string("no ") + what + " given (an empty path)"};
  return Done{};
}

BodyState state_of(const Body& b) { return BodyState{b.x, b.q, b.velocity(), b.angular_velocity()}; }

Result<Checkpoint> parsed_checkpoint(std::string_view text) {
  Result<Checkpoint> parsed = parse_checkpoint(text);
  if (!parsed) return Error{"not a checkpoint: " + parsed.error()};
  return parsed;
}

}  // namespace

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&& other) noexcept = default;
Simulation& Simulation::operator=(Simulation&& other) noexcept = default;

Result<Simulation> Simulation::create(const Scene& scene) {
  Result<World> world = Scene::Impl::of(scene).world_to_run();
  if (!world) return world.failure();
  return Simulation(std::make_unique<Impl>(std::move(world).value()));
}

Status Simulation::record(const std::filesystem::path& dir, bool contacts) {
  if (Status r = check_path(dir, "output folder"); !r) return r;
  if (Status r = impl_->not_recording(); !r) return r;
  Result<RunOutputs> created = RunOutputs::create(dir, impl_->world, FrameStats::kColumns, contacts);
  if (!created) return created.failure();
  impl_->outputs.emplace(std::move(created).value());
  impl_->records_contacts = contacts;
  return Done{};
}

Status Simulation::write_animation() const {
  if (!impl_->outputs) return Error{"the simulation records nothing (record(dir) first)"};
  if (Result<size_t> r = impl_->outputs->write_glb(); !r) return r.failure();
  return Done{};
}

Status Simulation::stop_recording() {
  if (Status r = write_animation(); !r) return r;
  impl_->outputs.reset();
  return Done{};
}

std::vector<std::filesystem::path> Simulation::recorded_files() const {
  std::vector<std::filesystem::path> files;
  if (!impl_->outputs) return files;
  for (const std::string& name : impl_->outputs->file_names()) files.push_back(impl_->outputs->dir() / name);
  return files;
}

Result<FrameStats> Simulation::step(int frames) {
  if (frames < 0) return Error{"the number of frames must be >= 0, got " + std::to_string(frames)};
  for (int i = 0; i < frames; ++i) {
    try {
      impl_->last = impl_->loop->step();
    } catch (const std::exception& e) {
      // A bug, not the user's input (which is checked before): said, not thrown across the API.
      return Error{"frame " + std::to_string(impl_->world.frame + 1) + " failed: " + e.what()};
    }
    if (impl_->outputs) {
      if (Result<bool> r = impl_->outputs->add_frame(impl_->world, impl_->last.values(), impl_->loop->contacts()); !r) {
        // The files hold the frames before this one; the recording ends so
        // that no later frame leaves a gap in them.
        (void)impl_->outputs->write_glb();
        impl_->outputs.reset();
        return r.failure();
      }
    }
  }
  return impl_->last;
}

int Simulation::frame() const { return impl_->world.frame; }
double Simulation::time() const { return impl_->world.time; }
const FrameStats& Simulation::stats() const { return impl_->last; }
std::uint64_t Simulation::state_hash() const { return oba::state_hash(impl_->world); }
int Simulation::body_count() const { return static_cast<int>(impl_->world.bodies.size()); }

std::optional<BodyId> Simulation::find_body(std::string_view name) const {
  for (size_t i = 0; i < impl_->world.bodies.size(); ++i) {
    if (impl_->world.bodies[i].name == name) return BodyId{static_cast<int>(i)};
  }
  return std::nullopt;
}

std::string Simulation::body_name(BodyId id) const { return impl_->has(id) ? impl_->body(id).name : std::string(); }

Result<BodyKind> Simulation::body_kind(BodyId id) const {
  if (!impl_->has(id)) return impl_->no_body(id);
  return impl_->body(id).kind;
}

Result<double> Simulation::mass(BodyId id) const {
  if (!impl_->has(id)) return impl_->no_body(id);
  return impl_->body(id).mass;
}

Result<BodyState> Simulation::body(BodyId id) const {
  if (!impl_->has(id)) return impl_->no_body(id);
  return state_of(impl_->body(id));
}

std::vector<BodyState> Simulation::bodies() const {
  std::vector<BodyState> states;
  states.reserve(impl_->world.bodies.size());
  for (const Body& b : impl_->world.bodies) states.push_back(state_of(b));
  return states;
}

std::vector<ContactPoint> Simulation::contacts() const {
  std::vector<ContactPoint> points;
  for (const collision::Contact& c : impl_->loop->contacts()) {
    points.push_back(ContactPoint{BodyId{c.body_a}, BodyId{c.body_b}, c.point, c.n});
  }
  return points;
}

Status Simulation::set_bodies(std::span<const BodyState> states) {
  World& world = impl_->world;
  if (states.size() != world.bodies.size()) {
    return Error{std::to_string(states.size()) + " states for " + std::to_string(world.bodies.size()) + " bodies"};
  }
  // Every problem of every body, each at "/bodies/<i>/<field>", with the
  // words of a scene's start.
  scene::Diagnostics d(world.name);
  const std::vector<BodyState> current = bodies();
  bool moves = false;
  for (size_t i = 0; i < states.size(); ++i) {
    const Body& b = world.bodies[i];
    const BodyState& s = states[i];
    const BodyState& now = current[i];
    scene::ValueChecks v(d, scene::child_pointer("/bodies", i));
    v.vec3("position", s.position, scene::Range::kCoordinate);
    v.vec3("velocity", s.velocity, scene::Range::kSpeed);
    v.vec3("angular_velocity", s.angular_velocity, scene::Range::kSpeed);
    const bool turned = s.orientation.coeffs() != now.orientation.coeffs();
    // Kept as given (a state read and written back keeps its bits), so it
    // must already be unit.
    if (turned) v.report("orientation", scene::unit_quaternion_problem(s.orientation));
    const bool differs = s.position != now.position || turned || s.velocity != now.velocity ||
                         s.angular_velocity != now.angular_velocity;
    if (!b.is_dynamic() && differs) {
      v.report("", "body '" + b.name + "' is " + to_string(b.kind) + "; only dynamic bodies can be set");
    }
    moves = moves || s.position != now.position || turned;
  }
  if (!d.empty()) return d.to_error();
  const Checkpoint before = capture_checkpoint(world);
  for (size_t i = 0; i < states.size(); ++i) {
    Body& b = world.bodies[i];
    if (!b.is_dynamic()) continue;
    const BodyState& s = states[i];
    const BodyState& now = current[i];
    // Each field that changed, the pose before the momenta: l = I_world ω
    // takes the new orientation.
    if (s.position != now.position) b.x = s.position;
    if (s.orientation.coeffs() != now.orientation.coeffs()) b.q = s.orientation;
    if (s.velocity != now.velocity) b.p = b.mass * s.velocity;
    if (s.angular_velocity != now.angular_velocity) b.l = b.inertia_world() * s.angular_velocity;
    if (!b.p.allFinite() || !b.l.allFinite()) {
      (void)restore_checkpoint(before, world);
      return Error{"body '" + b.name + "': its momentum overflows: the velocity is too large for its mass"};
    }
  }
  if (moves) {
    if (Status r = impl_->refuse_overlaps(before); !r) return r;
  }
  impl_->restart();
  return Done{};
}

Status Simulation::set_body(BodyId id, const BodyState& state) {
  if (!impl_->has(id)) return impl_->no_body(id);
  std::vector<BodyState> states = bodies();
  states[static_cast<size_t>(id.index)] = state;
  return set_bodies(states);
}

std::string Simulation::checkpoint() { return format_checkpoint(impl_->take_checkpoint()); }

Status Simulation::restore(std::string_view text) {
  Result<Checkpoint> c = parsed_checkpoint(text);
  if (!c) return c.failure();
  return impl_->restore(c.value());
}

Status Simulation::resume_recording(const std::filesystem::path& dir, std::string_view checkpoint) {
  Result<Checkpoint> c = parsed_checkpoint(checkpoint);
  if (!c) return c.failure();
  return impl_->resume_recording(dir, c.value());
}

Status Simulation::save_checkpoint(const std::filesystem::path& file) {
  if (Status r = check_path(file, "checkpoint file"); !r) return r;
  if (Result<size_t> r = write_checkpoint(file, impl_->take_checkpoint()); !r) return r.failure();
  return Done{};
}

Status Simulation::load_checkpoint(const std::filesystem::path& file) {
  Result<Checkpoint> c = read_checkpoint(file);
  if (!c) return c.failure();
  return impl_->restore(c.value());
}

Status Simulation::reset() { return impl_->restore(impl_->initial); }

}  // namespace oba
