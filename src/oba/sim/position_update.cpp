#include "oba/sim/position_update.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "oba/collision/critical_vertices.h"
#include "oba/geometry/rotation.h"
#include "oba/qp/polish.h"
#include "oba/sim/stage_qp.h"

namespace oba {
namespace {

// The nonlinear objective needs no absolute floor below this (m², the square
// of a displacement far below anything visible) to call itself unchanged.
constexpr double kObjectiveFloor = 1e-14;

// Joints close to a tenth of the overlap tolerance: a chain of n links then
// keeps its far end within n/10 of that tolerance of where it should be.
constexpr double kJointTolerance = 0.1;

// A turn or a plane's tilt below this (rad) gives margins too small to make
// a QP infeasible: a turn's ½ θ² |u| is under 1e-12 of a body's size, a
// tilt's under 1e-6 of the last step's slide and turn (PositionQp). An
// infeasible QP with no larger one goes straight to the rollback
// (drop_margins).
constexpr double kNegligibleTurn = 1e-6;

// The relative duality gap a stalled position QP may keep (stage_qp.h).
constexpr double kStalledGap = 1e-6;

// Every dynamic body of the world, in order.
void all_dynamic(const World& world, std::vector<int>& out) {
  out.clear();
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    if (world.bodies[i].is_dynamic()) out.push_back(static_cast<int>(i));
  }
}

// The poses of `bodies`, in their order, into `p`, which keeps its storage.
void current_poses(const World& world, std::span<const int> bodies, std::vector<Pose>& p) {
  p.resize(bodies.size());
  for (size_t k = 0; k < p.size(); ++k) p[k] = world.bodies[static_cast<size_t>(bodies[k])].pose();
}

// The iterates to roll back to, a stack whose pose vectors are reused from
// push to push and run to run.
class IterateStack {
 public:
  void push(const World& world, std::span<const int> bodies) {
    if (size_ == poses_.size()) poses_.emplace_back();
    current_poses(world, bodies, poses_[size_++]);
  }
  bool empty() const { return size_ == 0; }
  const std::vector<Pose>& back() const { return poses_[size_ - 1]; }
  void pop_back() { --size_; }
  void clear() { size_ = 0; }

 private:
  std::vector<std::vector<Pose>> poses_;
  size_t size_ = 0;
};

void restore(World& world, std::span<const int> bodies, const std::vector<Pose>& p) {
  for (size_t k = 0; k < p.size(); ++k) {
    Body& b = world.bodies[static_cast<size_t>(bodies[k])];
    b.x = p[k].position;
    b.q = p[k].orientation;
  }
}

}  // namespace

// How far body b may still move: its displacement to the target, and the
// sweep of its farthest point by the remaining rotation.
BodyReach reach_of(const World& world, const Body& b, const Pose& target) {
  if (!b.is_dynamic() || !world.settings.solver.look_ahead) return {};
  Vec3 dx, dr;
  target_perturbation(b.pose(), target, dx, dr);
  const Shape& shape = world.shape_of(b);
  return {dx, shape.is_round() ? 0.0 : dr.norm() * shape.radius()};
}

// How much closer the bodies of a pair may come on their way to the targets:
// the approach of their translations along the separating plane's normal n
// (from A to B), plus both sweeps. Translated by s relative to A, B's gap
// along n becomes gap + s·n, and a positive gap along any direction
// separates two convex bodies, so only the part of the relative shift
// against n can close the pair. Bodies that move together or apart do not
// approach each other: a bound of each body's own distance (|Δx_a| + |Δx_b|)
// made every neighbour of a falling grid of spheres a close pair, and the
// norm |Δx_a − Δx_b| still paired every sphere of a pile pressed into the
// Hourglass's funnel with those two layers above it (12,800 pairs).
double pair_reach(const BodyReach& a, const BodyReach& b, const Vec3& n) {
  return std::max(0.0, (a.shift - b.shift).dot(n)) + a.sweep + b.sweep;
}

// The state of one run of the loop of Table 1.
struct PositionUpdate::Loop {
  PositionUpdateStats stats;
  IterateStack history;  // iterates to roll back to
  std::vector<BodyReach> reach;
  bool last_feasible = true, elastic = false;
  double objective_before_step = std::numeric_limits<double>::infinity();
  // The iterate with the least overlap beyond the tolerance (then the least
  // objective), kept for a loop that stops at its cap.
  std::vector<Pose> best;
  double best_excess = std::numeric_limits<double>::infinity(), best_objective = 0.0;
  double excess = 0.0;      // the deepest overlap beyond the tolerance at the current iterate
  // Per body, the angle it turned by and its translation in the last step
  // (PositionQp::build's LastStep).
  std::vector<double> last_turns;
  std::vector<Vec3> last_shifts;
  qp::Result result;        // the present QP's, swapped with last_result on a step
  qp::Result last_result;   // the last successful QP and its layout, for polish_guess
  PositionQp::Layout last_layout;
  Eigen::VectorXd guess_x, guess_y, guess_z;  // in their heads (qp::grown_head)

  // The state of a fresh run for `bodies` bodies; the vectors keep their storage.
  void start(size_t bodies) {
    stats = {};
    history.clear();
    reach.assign(bodies, BodyReach{});  // zero for the bodies outside the run
    last_turns.assign(bodies, 0.0);
    last_shifts.assign(bodies, Vec3::Zero());
    last_feasible = true;
    elastic = false;
    objective_before_step = std::numeric_limits<double>::infinity();
    best_excess = std::numeric_limits<double>::infinity();
    best_objective = 0.0;
    excess = 0.0;
    last_result.x.resize(0);
  }
};

PositionUpdate::PositionUpdate(qp::Backend backend)
    : solver_(qp::make_solver(backend, position_qp_settings())), loop_(std::make_unique<Loop>()) {}

PositionUpdate::PositionUpdate(std::unique_ptr<qp::Solver> solver, std::unique_ptr<qp::Solver> fallback)
    : solver_(std::move(solver)), fallback_(std::move(fallback)), loop_(std::make_unique<Loop>()) {}

PositionUpdate::~PositionUpdate() = default;
PositionUpdate::PositionUpdate(PositionUpdate&&) noexcept = default;
PositionUpdate& PositionUpdate::operator=(PositionUpdate&&) noexcept = default;

void PositionUpdate::clear_pairs() {
  // Last first, so that add_pair gives pair k the storage pair k had: a run
  // that repeats the last one's sizes then finds every critical set large
  // enough.
  for (auto p = pairs_.rbegin(); p != pairs_.rend(); ++p) spare_pairs_.push_back(std::move(*p));
  pairs_.clear();
  index_.clear();
}

int PositionUpdate::find_pair(const collision::PartPair& parts) const {
  const auto it = std::lower_bound(index_.begin(), index_.end(), parts,
                                   [&](int k, const collision::PartPair& key) { return pairs_[static_cast<size_t>(k)].parts < key; });
  return it != index_.end() && pairs_[static_cast<size_t>(*it)].parts == parts ? *it : -1;
}

ClosePair& PositionUpdate::add_pair(const collision::PartPair& parts) {
  ClosePair fresh;
  if (!spare_pairs_.empty()) {
    fresh = std::move(spare_pairs_.back());
    spare_pairs_.pop_back();
    fresh.critical_a.clear();
    fresh.critical_b.clear();
    fresh.plane = {};
    fresh.nx = Vec3::UnitX();
    fresh.ny = Vec3::UnitY();
    fresh.load = 0.0;
    fresh.tilt = 0.0;
    fresh.overlapped = false;
  }
  fresh.parts = parts;
  new_pairs_.push_back(static_cast<int>(pairs_.size()));
  pairs_.push_back(std::move(fresh));
  return pairs_.back();
}

double PositionUpdate::objective(const World& world, const PositionTargets& targets) {
  std::vector<int> all;
  all_dynamic(world, all);
  return objective(world, targets, all);
}

double PositionUpdate::objective(const World& world, const PositionTargets& targets, std::span<const int> bodies) {
  double total = 0.0;
  for (int body : bodies) {
    const size_t i = static_cast<size_t>(body);
    const Body& b = world.bodies[i];
    Vec3 dx, dr;
    target_perturbation(b.pose(), targets.pose[i], dx, dr);
    if (world.settings.solver.objective == PositionObjective::kDiameterWeighted) {
      const double diameter = world.shape_of(b).diameter();
      total += dx.squaredNorm() + diameter * diameter * dr.squaredNorm();
    } else {
      total += b.mass * dx.squaredNorm() + dr.dot(b.inertia_world() * dr);
    }
  }
  return total;
}

int PositionUpdate::detect(const World& world, const std::vector<BodyReach>& reach, double& max_excess) {
  const SolverSettings& s = world.settings.solver;
  poses_.resize(world.bodies.size());
  for (int i : scope_) poses_[static_cast<size_t>(i)] = world.bodies[static_cast<size_t>(i)].pose();
  double max_reach = 0.0;  // bounds every pair's reach by twice itself
  for (int body : bodies_) {
    const size_t i = static_cast<size_t>(body);
    max_reach = std::max(max_reach, reach[i].shift.norm() + reach[i].sweep);
  }

  // Find current close pairs and add them to S (Table 1, first step).
  seen_.assign(pairs_.size(), 0);
  new_pairs_.clear();
  const auto& found = detector_.find_close_pairs(world, poses_, s.close_distance + 2.0 * max_reach, scope_);
  for (const collision::ClosePair& cp : found) {
    const size_t a = static_cast<size_t>(cp.parts.body_a), b = static_cast<size_t>(cp.parts.body_b);
    int k = find_pair(cp.parts);  // the broad phase names each pair once, so new ones need no lookup
    if (k < 0) {
      if (cp.plane.distance >= s.close_distance + pair_reach(reach[a], reach[b], cp.plane.n)) continue;
      k = static_cast<int>(pairs_.size());
      add_pair(cp.parts);
      seen_.push_back(0);
    }
    pairs_[static_cast<size_t>(k)].plane = cp.plane;
    seen_[static_cast<size_t>(k)] = 1;
  }
  // The new pairs come in the broad phase's order, sorted by parts: one merge
  // puts them into the index.
  merged_.resize(index_.size() + new_pairs_.size());
  const auto by_parts = [&](int i, int j) { return pairs_[static_cast<size_t>(i)].parts < pairs_[static_cast<size_t>(j)].parts; };
  std::merge(index_.begin(), index_.end(), new_pairs_.begin(), new_pairs_.end(), merged_.begin(), by_parts);
  index_.swap(merged_);

  // Every pair of S gets its plane at the current positions (never the QP's
  // δx, δy: section 3.1.4) and its critical vertices added to C.
  int added = 0;
  max_excess = -std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < pairs_.size(); ++k) {
    ClosePair& pair = pairs_[k];
    const collision::PartPair& pp = pair.parts;
    const collision::PlacedPart pa = collision::place(world, poses_, pp.body_a, pp.part_a);
    const collision::PlacedPart pb = collision::place(world, poses_, pp.body_b, pp.part_b);
    if (seen_[k] == 0) pair.plane = collision::separating_plane(pa, pb, detector_.cache(pp), detector_.scratch());
    collision::tangent_frame(pair.plane.n, pair.nx, pair.ny);
    const double look_ahead =
        pair_reach(reach[static_cast<size_t>(pp.body_a)], reach[static_cast<size_t>(pp.body_b)], pair.plane.n);
    collision::find_critical_vertices(pa, pb, pair.plane, s.slab_width + look_ahead, critical_scratch_);
    for (int v : critical_scratch_.a) added += ClosePair::add_critical(pair.critical_a, v) ? 1 : 0;
    for (int v : critical_scratch_.b) added += ClosePair::add_critical(pair.critical_b, v) ? 1 : 0;
    const double tolerance =
        s.overlap_tolerance * std::min(world.shape_of(world.bodies[static_cast<size_t>(pp.body_a)]).diameter(),
                                       world.shape_of(world.bodies[static_cast<size_t>(pp.body_b)]).diameter());
    const double excess = -pair.plane.distance - tolerance;
    pair.overlapped = pair.overlapped || excess > 0.0;
    max_excess = std::max(max_excess, excess);
  }
  // A joint's common point that came apart (linearisation of (26)) counts
  // like an overlap: the loop goes on until it is closed.
  for (const Joint& j : joints_) {
    double size = world.shape_of(world.bodies[static_cast<size_t>(j.body_a)]).diameter();
    if (j.body_b >= 0) size = std::min(size, world.shape_of(world.bodies[static_cast<size_t>(j.body_b)]).diameter());
    max_excess = std::max(max_excess, world.joint_gap(j).norm() - kJointTolerance * s.overlap_tolerance * size);
  }
  return added;
}

void PositionUpdate::apply_step(World& world, const PositionTargets& targets, Eigen::Ref<const Eigen::VectorXd> x) {
  for (int body : bodies_) {
    const size_t i = static_cast<size_t>(body);
    Body& b = world.bodies[i];
    const int v = qp_builder_.body_variable(static_cast<int>(i));
    if (v < 0) {
      // Unconstrained: the QP's optimum is the target, exactly.
      b.x = targets.pose[i].position;
      b.q = targets.pose[i].orientation;
      continue;
    }
    b.x += x.segment<3>(v);
    const int vr = qp_builder_.turn_variable(static_cast<int>(i));
    b.q = vr < 0 ? targets.pose[i].orientation : (quat_from_rotation_vector(x.segment<3>(vr)) * b.q).normalized();
  }
}

PositionUpdateStats PositionUpdate::run(World& world, const PositionTargets& targets) {
  all_dynamic(world, all_bodies_);
  return run(world, targets, all_bodies_, world.joints);
}

PositionUpdateStats PositionUpdate::run(World& world, const PositionTargets& targets, std::span<const int> bodies,
                                        std::span<const Joint> joints) {
  const SolverSettings& s = world.settings.solver;
  bodies_ = bodies;
  joints_ = joints;
  // The broad phase's bodies: the run's and, merged in order, those that cannot move.
  scope_.clear();
  size_t next = 0;
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    const bool mine = next < bodies.size() && static_cast<size_t>(bodies[next]) == i;
    if (mine) ++next;
    if (mine || !world.bodies[i].is_dynamic()) scope_.push_back(static_cast<int>(i));
  }
  clear_pairs();
  Loop& loop = *loop_;
  loop.start(world.bodies.size());
  current_poses(world, bodies_, loop.best);
  bool converged = false;
  for (int iteration = 0;; ++iteration) {
    const int added = find_pairs(world, targets, loop);
    const double objective_now = objective(world, targets, bodies_);
    remember_best(world, objective_now, loop);
    if (iteration > 0 && has_converged(loop, added, objective_now, s.improvement_tolerance)) {
      converged = true;
      break;
    }
    if (loop.stats.iterations >= s.max_position_iterations) break;

    qp_builder_.build(world, targets, pairs_, joints_, LastStep{loop.last_turns, loop.last_shifts}, loop.elastic,
                      problem_);
    if (problem_.num_variables() == 0) {
      // Nothing constrains any body: every one goes to its target.
      apply_step(world, targets, Eigen::VectorXd());
      converged = true;
      break;
    }
    qp::Result& result = loop.result;
    solve_step(s, loop, result);
    ++loop.stats.iterations;
    if (!stage_failed(result)) {
      take_step(world, targets, result, objective_now, loop);
      continue;
    }
    if (result.status != qp::Status::PrimalInfeasible) {
      // Unsolved, not infeasible: stepping back or going elastic would
      // answer a question the solver never asked.
      ++loop.stats.warnings;
      if (!feasible_point(problem_, result)) break;
      take_step(world, targets, result, objective_now, loop);
      continue;
    }
    // The margins of the last step's turns and tilts make rows stricter:
    // they may close a tight jam that the rows alone leave open. Before an
    // infeasibility pops an iterate, the QP is solved again where it is
    // without them; popping straight away would re-solve the earlier
    // iterate without margins, take the same step and meet the same QP
    // again.
    if (drop_margins(loop)) continue;
    if (!roll_back(world, loop)) break;
  }
  PositionUpdateStats stats = finish(world, targets, converged, loop);
  // The bodies and joints are the caller's island's, which change after the run.
  bodies_ = {};
  joints_ = {};
  return stats;
}

int PositionUpdate::find_pairs(const World& world, const PositionTargets& targets, Loop& loop) {
  for (int body : bodies_) {
    const size_t i = static_cast<size_t>(body);
    loop.reach[i] = reach_of(world, world.bodies[i], targets.pose[i]);
  }
  return detect(world, loop.reach, loop.excess);
}

void PositionUpdate::remember_best(const World& world, double objective_now, Loop& loop) const {
  const double positive_excess = std::max(0.0, loop.excess);
  if (positive_excess < loop.best_excess ||
      (positive_excess == loop.best_excess && objective_now < loop.best_objective)) {
    current_poses(world, bodies_, loop.best);
    loop.best_excess = positive_excess;
    loop.best_objective = objective_now;
  }
}

bool PositionUpdate::has_converged(const Loop& loop, int added, double objective_now, double improvement_tolerance) {
  // At the targets (objective zero) nothing can improve: one QP suffices.
  const double before = loop.objective_before_step;
  const bool unchanged = objective_now <= kObjectiveFloor ||
                         std::abs(before - objective_now) <=
                             improvement_tolerance * std::max(before, objective_now) + kObjectiveFloor;
  return loop.last_feasible && added == 0 && loop.excess <= 0.0 && unchanged;
}

void PositionUpdate::solve_step(const SolverSettings& settings, Loop& loop, qp::Result& result) {
  // The last QP's duals, carried to this QP's rows (new pairs and critical
  // vertices get none) and read at x = 0, where this QP starts, usually
  // name its active set, or come within a few rows of it: polish_guess
  // (stage_qp.h's guess) then replaces the interior-point solve by a few
  // factorisations. The tail of a pressed pile, where each QP moves the
  // bodies a little less, is made of such QPs (docs/position-update.md).
  // The first QP of a frame takes the last frame's last QP's duals, by pair
  // and vertex (pair_warm_start.h): a pile at rest presses on the same
  // vertices frame after frame. The guess lives in the heads of buffers
  // that only grow (qp::grown_head).
  const Eigen::Index n = problem_.num_variables(), m = problem_.num_constraints();
  const bool within = settings.active_set_guess && loop.last_feasible && loop.last_result.x.size() > 0 &&
                      qp_builder_.carry_duals(loop.last_layout, loop.last_result.y, loop.last_result.z,
                                              qp::grown_head(loop.guess_y, m), qp::grown_head(loop.guess_z, n));
  const bool across = !within && settings.warm_start_frames && loop.stats.iterations == 0 &&
                      memory_.backoff.should_try() &&
                      memory_.recall(qp_builder_.layout(), pairs_, static_cast<int>(n), static_cast<int>(m),
                                     qp::grown_head(loop.guess_y, m), qp::grown_head(loop.guess_z, n)) > 0;
  // The interior-point method can stall on a degenerate QP, as on the
  // response stages' (stage_qp.h): the reference backend gets a try, on QPs
  // small enough for it, unless the QP is proven infeasible, which the loop
  // answers by rolling back.
  StageQpOptions options;
  options.stage = QpStage::kPosition;
  options.pairs = static_cast<int>(pairs_.size());
  options.stalled_gap = kStalledGap;
  options.infeasibility_is_final = true;
  if (within || across) {
    qp::grown_head(loop.guess_x, n).setZero();
    options.guess_x = &loop.guess_x;
    options.guess_y = &loop.guess_y;
    options.guess_z = &loop.guess_z;
  }
  loop.stats.qps += solve_stage_qp(*solver_, fallback_, log_, problem_, options, result);
  if (across) memory_.backoff.record(guess_taken(result));
}

void PositionUpdate::take_step(World& world, const PositionTargets& targets, qp::Result& result,
                               double objective_now, Loop& loop) {
  qp_builder_.read_loads(result.y, pairs_);
  std::swap(loop.last_result, result);  // no copy: `result` is not used after the step
  loop.last_layout = qp_builder_.layout();
  loop.history.push(world, bodies_);
  apply_step(world, targets, loop.last_result.x);
  for (int body : bodies_) {
    const int vr = qp_builder_.turn_variable(body);
    loop.last_turns[static_cast<size_t>(body)] = vr < 0 ? 0.0 : loop.last_result.x.segment<3>(vr).norm();
    const int v = qp_builder_.body_variable(body);
    // A body without variables was in no pair of this QP (it went to its
    // target): no row of the next one has a margin for its motion.
    loop.last_shifts[static_cast<size_t>(body)] = v < 0 ? Vec3::Zero() : Vec3(loop.last_result.x.segment<3>(v));
  }
  const std::vector<int>& pair_var = qp_builder_.layout().pair_var;
  for (size_t k = 0; k < pairs_.size(); ++k) {
    const Eigen::Index v = pair_var[k];
    pairs_[k].tilt = std::hypot(loop.last_result.x[v], loop.last_result.x[v + 1]);
  }
  loop.objective_before_step = objective_now;
  loop.last_feasible = true;
}

bool PositionUpdate::feasible_point(const qp::Problem& problem, const qp::Result& result) {
  if (result.x.size() != problem.num_variables() || !result.x.allFinite()) return false;
  const qp::Residuals r = qp::compute_residuals(problem, result.x, result.y, result.z);
  return r.primal_relative <= qp::Settings().eps_primal;
}

bool PositionUpdate::drop_margins(Loop& loop) {
  bool any = false;
  for (int body : bodies_) {
    double& turn = loop.last_turns[static_cast<size_t>(body)];
    any = any || turn > kNegligibleTurn;
    turn = 0.0;
  }
  for (ClosePair& pair : pairs_) {
    any = any || (pair.overlapped && pair.tilt > kNegligibleTurn);  // only those pairs' rows kept the margin
    pair.tilt = 0.0;
  }
  if (any) loop.last_feasible = false;
  return any;
}

bool PositionUpdate::roll_back(World& world, Loop& loop) const {
  // Infeasible: roll back one iterate, keeping S and C (the margins
  // are off: drop_margins came first).
  loop.last_feasible = false;
  if (!loop.history.empty()) {
    restore(world, bodies_, loop.history.back());
    loop.history.pop_back();
    ++loop.stats.rollbacks;
  } else if (!loop.elastic) {
    loop.elastic = true;
    ++loop.stats.warnings;
  } else {
    return false;  // even the elastic QP failed: keep the run's start
  }
  return true;
}

PositionUpdateStats PositionUpdate::finish(World& world, const PositionTargets& targets, bool converged,
                                           Loop& loop) {
  PositionUpdateStats& stats = loop.stats;
  if (world.settings.solver.warm_start_frames && loop.last_result.x.size() > 0) {
    memory_.remember(loop.last_layout, pairs_, loop.last_result);
  } else {
    memory_.remember(loop.last_layout, {}, qp::Result{});  // nothing to carry
  }
  if (!converged) {
    stats.hit_iteration_cap = true;
    ++stats.warnings;
    if (loop.excess > 0.0 && loop.best_excess < loop.excess) {
      restore(world, bodies_, loop.best);
      find_pairs(world, targets, loop);
    }
  }
  stats.elastic = loop.elastic;
  stats.overlap_left = loop.excess > 0.0;
  stats.close_pairs = static_cast<int>(pairs_.size());
  for (const ClosePair& p : pairs_) {
    stats.critical_vertices += static_cast<int>(p.critical_a.size() + p.critical_b.size());
    stats.max_overlap = std::max(stats.max_overlap, -p.plane.distance);
  }
  stats.objective = objective(world, targets, bodies_);
  return stats;
}

const std::vector<collision::Contact>& PositionUpdate::find_current_contacts(const World& world) {
  clear_pairs();
  all_dynamic(world, all_bodies_);
  bodies_ = all_bodies_;
  joints_ = world.joints;
  scope_.clear();  // all
  for (size_t i = 0; i < world.bodies.size(); ++i) scope_.push_back(static_cast<int>(i));
  no_reach_.assign(world.bodies.size(), BodyReach{});
  double excess = 0.0;
  detect(world, no_reach_, excess);
  return find_contacts(world);
}

const std::vector<collision::Contact>& PositionUpdate::find_contacts(const World& world) {
  contacts_.clear();
  poses_.resize(world.bodies.size());
  for (int i : scope_) poses_[static_cast<size_t>(i)] = world.bodies[static_cast<size_t>(i)].pose();
  for (const ClosePair& pair : pairs_) {
    const collision::PartPair& pp = pair.parts;
    collision::find_contact_points(collision::place(world, poses_, pp.body_a, pp.part_a),
                                   collision::place(world, poses_, pp.body_b, pp.part_b), pair.plane,
                                   world.settings.solver.contact_tolerance, contact_scratch_, contacts_);
  }
  return contacts_;
}

}  // namespace oba
