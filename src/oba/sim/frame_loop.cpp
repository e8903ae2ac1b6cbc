#include "oba/sim/frame_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <tuple>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "oba/sim/free_flight.h"
#include "oba/world/state_hash.h"

namespace oba {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Kinetic plus potential energy of a dynamic body (zero for the others).
double body_energy(const World& w, const Body& b) {
  return b.is_dynamic() ? b.kinetic_energy() - b.mass * w.settings.gravity.dot(b.x) : 0.0;
}

// owner_'s values for a body in no island (they are also lend_caches' codes).
constexpr int kCannotMove = collision::CollisionDetector::kCannotMove;  // static or animated
constexpr int kAsleep = collision::CollisionDetector::kStaysHere;

int resolve_threads(int setting) {
  if (setting > 0) return setting;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace

struct FrameLoop::Worker {
  explicit Worker(qp::Backend backend) : position(backend), momentum(backend), acceleration(backend) {}
  PositionUpdate position;
  MomentumUpdate momentum;
  AccelerationUpdate acceleration;
  PositionUpdateStats position_stats;
  MomentumUpdateStats momentum_stats;
  AccelerationUpdateStats joint_stats, acceleration_stats;
  std::vector<collision::Contact> contacts;
  int energy_limited = 0;
  int island_first = -1;  // the first body of the island it solved in the last frame (-1: none)

  // Records every QP of its stages into `log` (nullptr: none).
  void set_log(QpLog* log) {
    position.set_log(log);
    momentum.set_log(log);
    acceleration.set_log(log);
  }

  // Forgets what its stages remember between frames (their warm starts).
  void forget() {
    position.reset_caches();
    momentum.reset_warm_start();
    acceleration.reset_warm_start();
  }
};

struct FrameLoop::Pool {
  // TBB allows as many threads as cores unless told otherwise: asked for
  // more, a run gets them (the results do not change either way).
  explicit Pool(int threads)
      : limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads)), arena(threads) {}
  tbb::global_control limit;
  tbb::task_arena arena;
};

FrameLoop::~FrameLoop() = default;

void FrameLoop::wake_all() {
  awake_.resize(world_.bodies.size());
  for (size_t i = 0; i < world_.bodies.size(); ++i) awake_[i] = world_.bodies[i].is_dynamic() ? 1 : 0;
  calm_.assign(world_.bodies.size(), 0);
}

void FrameLoop::reset_caches() {
  position_.reset_caches();
  for (auto* list : {&workers_, &spare_}) {
    for (std::unique_ptr<Worker>& w : *list) w->forget();
  }
  retroactive_.reset();
  links_.forget_caches();  // its storage stays
  // The islands of the next frame link by the contacts of the world as it
  // stands, and every island starts awake: a checkpoint saves neither.
  contacts_ = position_.find_current_contacts(world_);
  wake_all();
}

FrameLoop::FrameLoop(World& world)
    : world_(world),
      position_(qp::parse_backend(world.settings.solver.qp_backend)),
      retroactive_(qp::parse_backend(world.settings.solver.qp_backend)) {
  move_animated_bodies(world_.time);
  // The accelerations at the start come from the contacts at the start, as
  // every later frame's do: a box resting on an incline must not take one
  // frame of free fall (and slide a millimetre) before its contacts brace it.
  contacts_ = position_.find_current_contacts(world_);
  AccelerationUpdate(qp::parse_backend(world.settings.solver.qp_backend)).apply(world_, contacts_);
  threads_ = resolve_threads(world_.settings.solver.threads);
  if (threads_ > 1) pool_ = std::make_unique<Pool>(threads_);
  wake_all();
}

void FrameLoop::set_qp_log(QpLog* log) {
  log_ = log;
  position_.set_log(log);
  retroactive_.set_log(log);
  for (auto* list : {&workers_, &spare_}) {
    for (const std::unique_ptr<Worker>& w : *list) w->set_log(log);
  }
}

void FrameLoop::for_islands(std::span<const int> which, const std::function<void(int)>& fn) {
  // A QP log records in island order: with one, the islands run in turn.
  if (pool_ == nullptr || log_ != nullptr || which.size() < 2) {
    for (int k : which) fn(k);
    return;
  }
  // One task per island: each writes only its own bodies and worker, so
  // the order the threads take them in changes nothing.
  pool_->arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, which.size(), 1),
        [&](const tbb::blocked_range<size_t>& r) {
          for (size_t i = r.begin(); i != r.end(); ++i) fn(which[i]);
        },
        tbb::simple_partitioner());
  });
}

void FrameLoop::apply_scripted_events() {
  for (const BlastEvent& e : world_.events) {
    if (e.frame != world_.frame) continue;
    for (Body& b : world_.bodies) {
      if (!b.is_dynamic()) continue;
      const Vec3 away = b.x - e.center;
      const double r = away.norm();
      if (r >= e.radius || r == 0.0) continue;
      b.p += e.impulse * (1.0 - r / e.radius) * away / r;
      const size_t i = static_cast<size_t>(&b - world_.bodies.data());
      awake_[i] = 1;  // a blast wakes what it hits, and build_islands its island
      calm_[i] = 0;
    }
  }
}

void FrameLoop::move_animated_bodies(double time) {
  animated_moving_.assign(world_.bodies.size(), 0);
  for (size_t i = 0; i < world_.bodies.size(); ++i) {
    Body& b = world_.bodies[i];
    if (b.kind != BodyKind::kAnimated) continue;
    const PathSample s = world_.paths[static_cast<size_t>(b.path)].sample(time);
    // Moving: it moved since the last call, or moves on. Its velocity alone
    // is zero on the frame that reaches its path's last key, or a pause,
    // although the body moved during that frame.
    animated_moving_[i] = s.pose.position != b.x || s.pose.orientation.coeffs() != b.q.coeffs() ||
                                  s.velocity != Vec3::Zero() || s.angular_velocity != Vec3::Zero()
                              ? 1
                              : 0;
    b.x = s.pose.position;
    b.q = s.pose.orientation;
    b.kinematic_v = s.velocity;
    b.kinematic_omega = s.angular_velocity;
  }
}

AccelerationUpdateStats FrameLoop::correct_jointed_velocities(Worker& w, const Island& island, double dt) {
  const std::vector<std::pair<Vec3, Vec3>>& before = accelerations_before_;
  // The accelerations of the linked bodies at the new positions, from the
  // joint rows alone (the contacts are braced by the momentum update next).
  const AccelerationUpdateStats joint_stats = w.acceleration.apply(world_, {}, island.joints, island.bodies);
  for (int body : island.bodies) {
    const size_t i = static_cast<size_t>(body);
    Body& b = world_.bodies[i];
    if (w.acceleration.in_last_qp(body)) {
      // v⁻ = v + ½ (a_old + a_new) Δt instead of v + a_old Δt.
      b.p += 0.5 * dt * b.mass * (b.a - before[i].first);
      b.l += 0.5 * dt * (b.inertia_world() * (b.alpha - before[i].second));
    }
    b.a = before[i].first;
    b.alpha = before[i].second;
  }
  return joint_stats;
}

int FrameLoop::limit_group_energy(const Worker& w, const Island& island) {
  // Linked only through dynamic bodies: a floor does not join the bodies on
  // it. A group touching an animated body is exempt, since the animator's
  // path may do work on it. The per-body arrays were reset for the frame;
  // an island writes only its own bodies' entries.
  auto link = [&](int a, int b) {
    const bool da = a >= 0 && world_.bodies[static_cast<size_t>(a)].is_dynamic();
    const bool db = b >= 0 && world_.bodies[static_cast<size_t>(b)].is_dynamic();
    if (da && db) energy_groups_.link(a, b);
    for (auto [self, other, dynamic] : {std::tuple{a, b, da}, std::tuple{b, a, db}}) {
      if (!dynamic) continue;
      linked_[static_cast<size_t>(self)] = 1;
      if (other >= 0 && world_.bodies[static_cast<size_t>(other)].kind == BodyKind::kAnimated) {
        exempt_[static_cast<size_t>(self)] = 1;
      }
    }
  };
  // The position update moved the bodies of its close pairs, touching or not
  // at the end; the impulses and forces act through the contacts.
  for (const ClosePair& p : w.position.close_pairs()) link(p.parts.body_a, p.parts.body_b);
  for (const collision::Contact& c : w.contacts) link(c.body_a, c.body_b);
  for (const Joint& j : island.joints) link(j.body_a, j.body_b);

  // Per group: energy at the start, now, and kinetic energy now.
  for (int i : island.bodies) group_energy_[static_cast<size_t>(i)] = {0.0, 0.0, 0.0};
  for (int body : island.bodies) {
    const size_t i = static_cast<size_t>(body);
    if (!linked_[i]) continue;
    const size_t g = static_cast<size_t>(energy_groups_.root(body));
    if (exempt_[i]) exempt_[g] = 1;
    const Body& b = world_.bodies[i];
    group_energy_[g][0] += energy_before_[i];
    group_energy_[g][1] += body_energy(world_, b);
    group_energy_[g][2] += b.kinetic_energy();
  }
  int scaled = 0;
  for (int body : island.bodies) {
    const size_t i = static_cast<size_t>(body);
    if (!linked_[i]) continue;
    const size_t g = static_cast<size_t>(energy_groups_.root(body));
    const auto [before, now, kinetic] = group_energy_[g];
    if (exempt_[g] || now <= before || kinetic <= 0.0) continue;
    // ½ s² Σ m v² loses exactly the excess (all of the kinetic energy when
    // the excess is larger: the rest is potential energy that the
    // positions gave, which velocities cannot take back).
    const double s = std::sqrt(std::max(0.0, kinetic - (now - before)) / kinetic);
    Body& b = world_.bodies[i];
    b.p *= s;
    b.l *= s;
    if (g == i) ++scaled;
  }
  return scaled;
}

void FrameLoop::wake_linked_groups() {
  const size_t n = world_.bodies.size();
  island_awake_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    if (awake_[i]) island_awake_[static_cast<size_t>(groups_.root(static_cast<int>(i)))] = 1;
  }
  for (size_t i = 0; i < n; ++i) {
    if (!world_.bodies[i].is_dynamic() || awake_[i]) continue;
    if (!island_awake_[static_cast<size_t>(groups_.root(static_cast<int>(i)))]) continue;
    awake_[i] = 1;
    calm_[i] = 0;
  }
}

void FrameLoop::build_islands() {
  const size_t n = world_.bodies.size();
  const SolverSettings& s = world_.settings.solver;
  poses_.resize(n);
  reach_.assign(n, BodyReach{});
  moving_.assign(n, 0);
  link_scope_.clear();  // static bodies and animated ones at rest link nothing
  double max_reach = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Body& b = world_.bodies[i];
    poses_[i] = b.pose();
    if (awake_[i]) reach_[i] = reach_of(world_, b, targets_.pose[i]);
    max_reach = std::max(max_reach, reach_[i].shift.norm() + reach_[i].sweep);
    moving_[i] = (awake_[i] || animated_moving_[i]) ? 1 : 0;
    if (b.is_dynamic() || moving_[i]) link_scope_.push_back(static_cast<int>(i));
  }
  groups_.reset(n);
  wake_.assign(n, 0);
  near_animated_.assign(n, 0);
  auto link = [&](int a, int b) {
    const bool da = a >= 0 && world_.bodies[static_cast<size_t>(a)].is_dynamic();
    const bool db = b >= 0 && world_.bodies[static_cast<size_t>(b)].is_dynamic();
    if (da && db) {
      groups_.link(a, b);
    } else if (da != db) {
      // A moving animated body wakes the body it comes near and keeps it awake.
      const int self = da ? a : b, other = da ? b : a;
      if (other >= 0 && animated_moving_[static_cast<size_t>(other)]) {
        wake_[static_cast<size_t>(self)] = 1;
        near_animated_[static_cast<size_t>(self)] = 1;
      }
    }
  };
  // Close with the look-ahead of the position update: the pairs it would
  // find in its first detection. Two bodies at rest skip the narrow phase;
  // their contacts of the last frame link them.
  for (const collision::ClosePair& cp :
       links_.find_close_pairs(world_, poses_, s.close_distance + 2.0 * max_reach, link_scope_, moving_)) {
    const size_t a = static_cast<size_t>(cp.parts.body_a), b = static_cast<size_t>(cp.parts.body_b);
    const double reach = pair_reach(reach_[a], reach_[b], cp.plane.n);
    if (cp.plane.distance < s.close_distance + reach) link(cp.parts.body_a, cp.parts.body_b);
  }
  for (const collision::Contact& c : contacts_) link(c.body_a, c.body_b);
  for (const Joint& j : world_.joints) link(j.body_a, j.body_b);

  for (size_t i = 0; i < n; ++i) {
    if (!wake_[i]) continue;
    awake_[i] = 1;
    calm_[i] = 0;
  }
  wake_linked_groups();
  collect_islands(world_, groups_, awake_, islands_, island_scratch_);
  owner_.assign(n, kCannotMove);
  for (size_t i = 0; i < n; ++i) {
    if (world_.bodies[i].is_dynamic()) owner_[i] = kAsleep;
  }
  for (size_t k = 0; k < islands_.size(); ++k) {
    for (int b : islands_[k].bodies) owner_[static_cast<size_t>(b)] = static_cast<int>(k);
  }
}

std::unique_ptr<FrameLoop::Worker> FrameLoop::take_worker() {
  if (spare_.empty()) {
    auto w = std::make_unique<Worker>(qp::parse_backend(world_.settings.solver.qp_backend));
    w->set_log(log_);
    return w;
  }
  std::unique_ptr<Worker> w = std::move(spare_.back());
  spare_.pop_back();
  w->forget();
  w->island_first = -1;
  return w;
}

const std::vector<int>& FrameLoop::every_island() {
  all_islands_.resize(islands_.size());
  for (size_t k = 0; k < islands_.size(); ++k) all_islands_[k] = static_cast<int>(k);
  return all_islands_;
}

void FrameLoop::assign_workers() {
  for (std::unique_ptr<Worker>& w : workers_) {
    if (w != nullptr) spare_.push_back(std::move(w));
  }
  workers_.clear();
  workers_.resize(islands_.size());
  // The last frame's workers by the first body of their island (each body
  // is the first of at most one island).
  spare_by_first_.resize(world_.bodies.size(), -1);
  for (size_t s = 0; s < spare_.size(); ++s) {
    if (spare_[s]->island_first >= 0) spare_by_first_[static_cast<size_t>(spare_[s]->island_first)] = static_cast<int>(s);
  }
  for (size_t k = 0; k < islands_.size(); ++k) {
    int& s = spare_by_first_[static_cast<size_t>(islands_[k].bodies.front())];
    if (s < 0) continue;
    workers_[k] = std::move(spare_[static_cast<size_t>(s)]);
    s = -1;
  }
  // The map is all −1 again for the next frame.
  for (const std::unique_ptr<Worker>& w : spare_) {
    if (w != nullptr && w->island_first >= 0) spare_by_first_[static_cast<size_t>(w->island_first)] = -1;
  }
  std::erase(spare_, nullptr);
  for (std::unique_ptr<Worker>& w : workers_) {
    if (w == nullptr) w = take_worker();
  }
}

void FrameLoop::solve_positions(std::span<const int> which, FrameStats& stats) {
  // The islands' caches come from the store, by pair (close_pairs.h), and go back after.
  // A body of an island not solved now keeps its pairs' caches in the store, as a sleeping one does.
  lend_owner_.assign(owner_.size(), kAsleep);
  for (size_t i = 0; i < owner_.size(); ++i) {
    if (owner_[i] == kCannotMove) lend_owner_[i] = kCannotMove;
  }
  for (int k : which) {
    for (int b : islands_[static_cast<size_t>(k)].bodies) lend_owner_[static_cast<size_t>(b)] = k;
  }
  lend_to_.resize(islands_.size());
  for (size_t k = 0; k < islands_.size(); ++k) lend_to_[k] = &workers_[k]->position.detector();
  position_.detector().lend_caches(lend_owner_, lend_to_);
  for_islands(which, [&](int k) {
    const Island& island = islands_[static_cast<size_t>(k)];
    Worker& w = *workers_[static_cast<size_t>(k)];
    w.position_stats = w.position.run(world_, targets_, island.bodies, island.joints);
  });
  for (int k : which) {
    const PositionUpdateStats& p = workers_[static_cast<size_t>(k)]->position_stats;
    position_.detector().take_caches(workers_[static_cast<size_t>(k)]->position.detector());
    stats.qps += p.qps;
    stats.rollbacks += p.rollbacks;
    stats.warnings += p.warnings;
    stats.position_iterations = std::max(stats.position_iterations, p.iterations);
  }
}

const std::vector<int>& FrameLoop::merge_islands() {
  const size_t n = world_.bodies.size();
  dirty_.clear();
  link_scope_.clear();
  for (size_t i = 0; i < n; ++i) {
    poses_[i] = world_.bodies[i].pose();
    moving_[i] = awake_[i];
    if (world_.bodies[i].is_dynamic()) link_scope_.push_back(static_cast<int>(i));
  }
  // Two bodies of different islands (or one asleep) closer than the close
  // distance: their islands did not see each other.
  bool merged = false;
  for (const collision::ClosePair& cp :
       links_.find_close_pairs(world_, poses_, world_.settings.solver.close_distance, link_scope_, moving_)) {
    const int a = cp.parts.body_a, b = cp.parts.body_b;
    const int oa = owner_[static_cast<size_t>(a)], ob = owner_[static_cast<size_t>(b)];
    if (oa == ob) continue;
    groups_.link(a, b);
    merged = true;
  }
  if (!merged) return dirty_;
  wake_linked_groups();
  // The new islands: one that is an old island unchanged keeps its worker
  // and its result; the others are solved again, from the poses their parts
  // reached (update_positions), by the worker of their largest part, whose
  // last QP's duals (pair_warm_start.h) are the guess for most of their pairs.
  std::vector<int>& before = owner_before_merge_;
  before = owner_;
  island_sizes_before_merge_.resize(islands_.size());
  for (size_t k = 0; k < islands_.size(); ++k) island_sizes_before_merge_[k] = islands_[k].bodies.size();
  collect_islands(world_, groups_, awake_, islands_, island_scratch_);
  workers_before_merge_.swap(workers_);
  workers_.clear();
  workers_.resize(islands_.size());
  for (size_t k = 0; k < islands_.size(); ++k) {
    const std::vector<int>& bodies = islands_[k].bodies;
    const int j = before[static_cast<size_t>(bodies.front())];
    const auto was_in_j = [&](int b) { return before[static_cast<size_t>(b)] == j; };
    const bool same = j >= 0 && island_sizes_before_merge_[static_cast<size_t>(j)] == bodies.size() &&
                      std::all_of(bodies.begin(), bodies.end(), was_in_j);
    if (same) {
      workers_[k] = std::move(workers_before_merge_[static_cast<size_t>(j)]);
      continue;
    }
    dirty_.push_back(static_cast<int>(k));
    // Each old island lies in one new island, so its worker is free here.
    int largest = -1;
    for (int b : bodies) {
      const int part = before[static_cast<size_t>(b)];
      if (part >= 0 && (largest < 0 || island_sizes_before_merge_[static_cast<size_t>(part)] >
                                           island_sizes_before_merge_[static_cast<size_t>(largest)])) {
        largest = part;
      }
    }
    if (largest >= 0) workers_[k] = std::move(workers_before_merge_[static_cast<size_t>(largest)]);
  }
  for (std::unique_ptr<Worker>& w : workers_before_merge_) {
    if (w != nullptr) spare_.push_back(std::move(w));
  }
  workers_before_merge_.clear();
  for (int k : dirty_) {
    if (workers_[static_cast<size_t>(k)] == nullptr) workers_[static_cast<size_t>(k)] = take_worker();
  }
  for (size_t k = 0; k < islands_.size(); ++k) {
    for (int b : islands_[k].bodies) owner_[static_cast<size_t>(b)] = static_cast<int>(k);
  }
  return dirty_;
}

void FrameLoop::respond(int k, double dt) {
  const Island& island = islands_[static_cast<size_t>(k)];
  Worker& w = *workers_[static_cast<size_t>(k)];
  w.contacts = w.position.find_contacts(world_);
  // The joint correction's QP counts with the acceleration stage's.
  w.joint_stats = island.joints.empty() ? AccelerationUpdateStats{} : correct_jointed_velocities(w, island, dt);
  // Apply impulses, then calculate new body accelerations.
  w.momentum_stats = w.momentum.apply(world_, w.contacts, island.joints);
  w.energy_limited = limit_group_energy(w, island);
  w.acceleration_stats = w.acceleration.apply(world_, w.contacts, island.joints, island.bodies);
}

void FrameLoop::update_sleep() {
  const SolverSettings& s = world_.settings.solver;
  // The hybrid's retroactive detection moves every body itself: no sleep there.
  const bool can_sleep = s.sleep.enabled && s.hybrid_max_collisions == 0;
  for (const Island& island : islands_) {
    bool asleep = can_sleep;
    for (int body : island.bodies) {
      const size_t i = static_cast<size_t>(body);
      const Body& b = world_.bodies[i];
      const bool calm =
          b.velocity().norm() < s.sleep.linear_speed && b.angular_velocity().norm() < s.sleep.angular_speed;
      calm_[i] = calm ? calm_[i] + 1 : 0;
      asleep = asleep && calm_[i] >= s.sleep.frames && !near_animated_[i];
    }
    if (!asleep) continue;
    for (int body : island.bodies) {
      Body& b = world_.bodies[static_cast<size_t>(body)];
      awake_[static_cast<size_t>(body)] = 0;
      b.p = Vec3::Zero();
      b.l = Vec3::Zero();
    }
  }
}

void FrameLoop::set_targets(double dt, FrameStats& stats) {
  // Targets: where free flight takes each awake dynamic body (section 3.1),
  // or, in the hybrid, where retroactive detection does (section 3.5); the
  // momenta at the end of that flight are the velocities before impulses.
  // A sleeping body's target is where it is.
  const size_t n = world_.bodies.size();
  const bool hybrid = world_.settings.solver.hybrid_max_collisions > 0;
  targets_.pose.resize(n);
  accelerations_before_.resize(n);
  energy_before_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    Body& b = world_.bodies[i];
    energy_before_[i] = body_energy(world_, b);
    targets_.pose[i] = b.pose();
    accelerations_before_[i] = {b.a, b.alpha};
    if (!b.is_dynamic() || hybrid || !awake_[i]) continue;
    targets_.pose[i] = free_flight_target(b, dt);
    const Mat3 inertia = b.inertia_world();
    b.p += b.mass * dt * b.a;
    b.l += dt * (inertia * b.alpha);
  }
  if (!hybrid) return;
  const RetroactiveStats rd = retroactive_.run(world_, dt, targets_);
  stats.rd_events = rd.events;
  stats.rd_seconds = rd.seconds;
  stats.warnings += rd.warnings;
  stats.qps += rd.qps;
}

void FrameLoop::update_positions(FrameStats& stats) {
  build_islands();
  assign_workers();
  const size_t n = world_.bodies.size();
  start_poses_.resize(n);
  for (size_t i = 0; i < n; ++i) start_poses_[i] = world_.bodies[i].pose();
  solve_positions(every_island(), stats);
  for (;;) {
    const std::vector<int>& again = merge_islands();
    if (again.empty()) break;
    // A merged island starts from where its parts' runs left its bodies:
    // most of them are at a local minimum already and only the pairs
    // between the parts are new, where a start from the frame's start poses
    // repeats the parts' whole loops (a 1000-cube pile that a falling cube
    // joins: twice the frame). Those poses may overlap across the parts,
    // which the loop resolves as it resolves a linearisation's overlap
    // (section 3.1.3). A run that still leaves an overlap (at its
    // iteration cap, or after a failed elastic QP) is run again from the
    // frame's start poses, which overlap nowhere, so that its run ends
    // without overlap even at the cap: the loop keeps its least overlapping
    // iterate, the start at worst. So is one that went elastic: its
    // overlapping start gave an infeasible QP with nothing to roll back to,
    // which from the frame's start only animated bodies pressing in can do.
    solve_positions(again, stats);
    restart_.clear();
    for (int k : again) {
      const PositionUpdateStats& p = workers_[static_cast<size_t>(k)]->position_stats;
      if (p.overlap_left || p.elastic) restart_.push_back(k);
    }
    if (restart_.empty()) continue;
    for (int k : restart_) {
      for (int b : islands_[static_cast<size_t>(k)].bodies) {
        Body& body = world_.bodies[static_cast<size_t>(b)];
        body.x = start_poses_[static_cast<size_t>(b)].position;
        body.q = start_poses_[static_cast<size_t>(b)].orientation;
      }
    }
    solve_positions(restart_, stats);
  }
}

void FrameLoop::respond_islands(double dt, FrameStats& stats) {
  const size_t n = world_.bodies.size();
  energy_groups_.reset(n);
  exempt_.assign(n, 0);
  linked_.assign(n, 0);
  group_energy_.resize(n);
  for_islands(every_island(), [&](int k) { respond(k, dt); });
  for (size_t k = 0; k < islands_.size(); ++k) workers_[k]->island_first = islands_[k].bodies.front();
  for (std::unique_ptr<Worker>& w : spare_) w->island_first = -1;

  // The contacts: the islands' in island order, then those the sleeping
  // bodies had when they fell asleep.
  previous_contacts_.swap(contacts_);
  contacts_.clear();
  last_momentum_ = MomentumUpdateStats{};
  for (size_t k = 0; k < islands_.size(); ++k) {
    const Worker& w = *workers_[k];
    contacts_.insert(contacts_.end(), w.contacts.begin(), w.contacts.end());
    const MomentumUpdateStats& m = w.momentum_stats;
    last_momentum_ += m;
    stats.close_pairs += w.position_stats.close_pairs;
    stats.critical_vertices += w.position_stats.critical_vertices;
    stats.qps += m.qps + w.joint_stats.qps + w.acceleration_stats.qps;
    stats.warnings += m.warnings + w.joint_stats.warnings + w.acceleration_stats.warnings;
    stats.acceleration_seconds += w.joint_stats.seconds + w.acceleration_stats.seconds;
    stats.energy_limited += w.energy_limited;
  }
  for (const collision::Contact& c : previous_contacts_) {
    const bool sleeping = (c.body_a >= 0 && owner_[static_cast<size_t>(c.body_a)] == kAsleep) ||
                          (c.body_b >= 0 && owner_[static_cast<size_t>(c.body_b)] == kAsleep);
    if (sleeping) contacts_.push_back(c);
  }
  stats.collisions = last_momentum_.collisions;
  stats.contacts = static_cast<int>(contacts_.size());
  stats.momentum_seconds = last_momentum_.seconds;
}

FrameStats FrameLoop::step() {
  const Clock::time_point start = Clock::now();
  const double dt = world_.settings.frame_time;
  const size_t n = world_.bodies.size();
  FrameStats stats;
  if (log_ != nullptr) log_->frame = world_.frame + 1;
  // Bodies added since the last frame (oba bench --release) start awake.
  for (size_t i = awake_.size(); i < n; ++i) awake_.push_back(world_.bodies[i].is_dynamic() ? 1 : 0);
  calm_.resize(n, 0);
  apply_scripted_events();

  // Update positions and find contact points, island by island; islands
  // that came near each other are merged and solved again.
  const Clock::time_point position_start = Clock::now();
  set_targets(dt, stats);
  move_animated_bodies(world_.time + dt);
  update_positions(stats);
  stats.position_seconds = seconds_since(position_start) - stats.rd_seconds;

  // Apply impulses and calculate new body accelerations, island by island.
  respond_islands(dt, stats);
  update_sleep();

  world_.frame += 1;
  world_.time = world_.frame * dt;  // no drift from summing Δt
  stats.frame = world_.frame;
  stats.time = world_.time;
  stats.islands = static_cast<int>(islands_.size());
  for (size_t i = 0; i < n; ++i) stats.awake_bodies += awake_[i];
  stats.kinetic_energy = world_.kinetic_energy();
  stats.potential_energy = world_.potential_energy();
  stats.state_hash = state_hash(world_);
  stats.seconds = seconds_since(start);
  return stats;
}

}  // namespace oba
