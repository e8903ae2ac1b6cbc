#include "oba/sim/position_update.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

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

// The relative duality gap a stalled position QP may keep (stage_qp.h).
constexpr double kStalledGap = 1e-6;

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

std::vector<Pose> current_poses(const World& world) {
  std::vector<Pose> p(world.bodies.size());
  for (size_t i = 0; i < p.size(); ++i) p[i] = world.bodies[i].pose();
  return p;
}

void restore(World& world, const std::vector<Pose>& p) {
  for (size_t i = 0; i < p.size(); ++i) {
    world.bodies[i].x = p[i].position;
    world.bodies[i].q = p[i].orientation;
  }
}

}  // namespace

PositionUpdate::PositionUpdate(qp::Backend backend) : solver_(qp::make_solver(backend, stage_qp_settings())) {}

PositionUpdate::PositionUpdate(std::unique_ptr<qp::Solver> solver, std::unique_ptr<qp::Solver> fallback)
    : solver_(std::move(solver)), fallback_(std::move(fallback)) {}

double PositionUpdate::objective(const World& world, const PositionTargets& targets) {
  double total = 0.0;
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    const Body& b = world.bodies[i];
    if (!b.is_dynamic()) continue;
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
  double max_reach = 0.0;  // bounds every pair's reach by twice itself
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    poses_[i] = world.bodies[i].pose();
    max_reach = std::max(max_reach, reach[i].shift.norm() + reach[i].sweep);
  }

  // Find current close pairs and add them to S (Table 1, first step).
  std::vector<char> seen(pairs_.size(), 0);
  const auto& found = detector_.find_close_pairs(world, poses_, s.close_distance + 2.0 * max_reach);
  for (const collision::ClosePair& cp : found) {
    const size_t a = static_cast<size_t>(cp.parts.body_a), b = static_cast<size_t>(cp.parts.body_b);
    auto it = index_.find(cp.parts);
    if (it == index_.end()) {
      if (cp.plane.distance >= s.close_distance + pair_reach(reach[a], reach[b], cp.plane.n)) continue;
      it = index_.emplace(cp.parts, static_cast<int>(pairs_.size())).first;
      ClosePair fresh;
      fresh.parts = cp.parts;
      pairs_.push_back(std::move(fresh));
      seen.push_back(0);
    }
    pairs_[static_cast<size_t>(it->second)].plane = cp.plane;
    seen[static_cast<size_t>(it->second)] = 1;
  }

  // Every pair of S gets its plane at the current positions (never the QP's
  // δx, δy: section 3.1.4) and its critical vertices added to C.
  int added = 0;
  max_excess = -std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < pairs_.size(); ++k) {
    ClosePair& pair = pairs_[k];
    const collision::PartPair& pp = pair.parts;
    const collision::PlacedPart pa = collision::place(world, poses_, pp.body_a, pp.part_a);
    const collision::PlacedPart pb = collision::place(world, poses_, pp.body_b, pp.part_b);
    if (seen[k] == 0) pair.plane = collision::separating_plane(pa, pb, detector_.cache(pp), detector_.scratch());
    collision::tangent_frame(pair.plane.n, pair.nx, pair.ny);
    const double look_ahead =
        pair_reach(reach[static_cast<size_t>(pp.body_a)], reach[static_cast<size_t>(pp.body_b)], pair.plane.n);
    collision::find_critical_vertices(pa, pb, pair.plane, s.slab_width + look_ahead, critical_scratch_);
    for (int v : critical_scratch_.a) added += ClosePair::add_critical(pair.critical_a, v) ? 1 : 0;
    for (int v : critical_scratch_.b) added += ClosePair::add_critical(pair.critical_b, v) ? 1 : 0;
    const double tolerance =
        s.overlap_tolerance * std::min(world.shape_of(world.bodies[static_cast<size_t>(pp.body_a)]).diameter(),
                                       world.shape_of(world.bodies[static_cast<size_t>(pp.body_b)]).diameter());
    max_excess = std::max(max_excess, -pair.plane.distance - tolerance);
  }
  // A joint's common point that came apart (linearisation of (26)) counts
  // like an overlap: the loop goes on until it is closed.
  for (const Joint& j : world.joints) {
    double size = world.shape_of(world.bodies[static_cast<size_t>(j.body_a)]).diameter();
    if (j.body_b >= 0) size = std::min(size, world.shape_of(world.bodies[static_cast<size_t>(j.body_b)]).diameter());
    max_excess = std::max(max_excess, world.joint_gap(j).norm() - kJointTolerance * s.overlap_tolerance * size);
  }
  return added;
}

void PositionUpdate::apply_step(World& world, const PositionTargets& targets, const Eigen::VectorXd& x) {
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    Body& b = world.bodies[i];
    if (!b.is_dynamic()) continue;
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

// The state of one run of the loop of Table 1.
struct PositionUpdate::Loop {
  PositionUpdateStats stats;
  std::vector<std::vector<Pose>> history;  // iterates to roll back to
  std::vector<BodyReach> reach;
  bool last_feasible = true, elastic = false;
  double objective_before_step = std::numeric_limits<double>::infinity();
  // The iterate with the least overlap beyond the tolerance (then the least
  // objective), kept for a loop that stops at its cap.
  std::vector<Pose> best;
  double best_excess = std::numeric_limits<double>::infinity(), best_objective = 0.0;
  double excess = 0.0;      // the deepest overlap beyond the tolerance at the current iterate
  qp::Result last_result;   // the last successful QP and its layout, for polish_guess
  PositionQp::Layout last_layout;
  Eigen::VectorXd guess_x, guess_y, guess_z;
};

PositionUpdateStats PositionUpdate::run(World& world, const PositionTargets& targets) {
  const SolverSettings& s = world.settings.solver;
  pairs_.clear();
  index_.clear();
  Loop loop;
  loop.reach.resize(world.bodies.size());
  loop.best = current_poses(world);
  bool converged = false;
  for (int iteration = 0;; ++iteration) {
    const int added = find_pairs(world, targets, loop);
    const double objective_now = objective(world, targets);
    remember_best(world, objective_now, loop);
    if (iteration > 0 && has_converged(loop, added, objective_now, s.improvement_tolerance)) {
      converged = true;
      break;
    }
    if (loop.stats.iterations >= s.max_position_iterations) break;

    qp_builder_.build(world, targets, pairs_, loop.elastic, problem_);
    if (problem_.num_variables() == 0) {
      // Nothing constrains any body: every one goes to its target.
      apply_step(world, targets, Eigen::VectorXd());
      converged = true;
      break;
    }
    qp::Result result;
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
    if (!roll_back(world, loop)) break;
  }
  return finish(world, targets, converged, loop);
}

int PositionUpdate::find_pairs(const World& world, const PositionTargets& targets, Loop& loop) {
  for (size_t i = 0; i < world.bodies.size(); ++i)
    loop.reach[i] = reach_of(world, world.bodies[i], targets.pose[i]);
  return detect(world, loop.reach, loop.excess);
}

void PositionUpdate::remember_best(const World& world, double objective_now, Loop& loop) {
  const double positive_excess = std::max(0.0, loop.excess);
  if (positive_excess < loop.best_excess ||
      (positive_excess == loop.best_excess && objective_now < loop.best_objective)) {
    loop.best = current_poses(world);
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
  // vertices frame after frame.
  const bool within = settings.active_set_guess && loop.last_feasible && loop.last_result.x.size() > 0 &&
                      qp_builder_.carry_duals(loop.last_layout, loop.last_result.y, loop.last_result.z,
                                              loop.guess_y, loop.guess_z);
  const bool across = !within && settings.warm_start_frames && loop.stats.iterations == 0 &&
                      memory_.backoff.should_try() &&
                      memory_.recall(qp_builder_.layout(), pairs_, problem_.num_variables(),
                                     problem_.num_constraints(), loop.guess_y, loop.guess_z) > 0;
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
    loop.guess_x.setZero(problem_.num_variables());
    options.guess_x = &loop.guess_x;
    options.guess_y = &loop.guess_y;
    options.guess_z = &loop.guess_z;
  }
  loop.stats.qps += solve_stage_qp(*solver_, fallback_, log_, problem_, options, result);
  if (across) memory_.backoff.record(guess_taken(result));
}

void PositionUpdate::take_step(World& world, const PositionTargets& targets, const qp::Result& result,
                               double objective_now, Loop& loop) {
  qp_builder_.read_loads(result.y, pairs_);
  loop.last_result = result;
  loop.last_layout = qp_builder_.layout();
  loop.history.push_back(current_poses(world));
  apply_step(world, targets, result.x);
  loop.objective_before_step = objective_now;
  loop.last_feasible = true;
}

bool PositionUpdate::feasible_point(const qp::Problem& problem, const qp::Result& result) {
  if (result.x.size() != problem.num_variables() || !result.x.allFinite()) return false;
  const qp::Residuals r = qp::compute_residuals(problem, result.x, result.y, result.z);
  return r.primal_relative <= qp::Settings().eps_primal;
}

bool PositionUpdate::roll_back(World& world, Loop& loop) {
  // Infeasible: roll back one iterate, keeping S and C.
  loop.last_feasible = false;
  if (!loop.history.empty()) {
    restore(world, loop.history.back());
    loop.history.pop_back();
    ++loop.stats.rollbacks;
  } else if (!loop.elastic) {
    loop.elastic = true;
    ++loop.stats.warnings;
  } else {
    return false;  // even the elastic QP failed: keep the frame's start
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
      restore(world, loop.best);
      find_pairs(world, targets, loop);
    }
  }
  stats.elastic = loop.elastic;
  stats.close_pairs = static_cast<int>(pairs_.size());
  for (const ClosePair& p : pairs_) {
    stats.critical_vertices += static_cast<int>(p.critical_a.size() + p.critical_b.size());
    stats.max_overlap = std::max(stats.max_overlap, -p.plane.distance);
  }
  stats.objective = objective(world, targets);
  return stats;
}

const std::vector<collision::Contact>& PositionUpdate::find_current_contacts(const World& world) {
  pairs_.clear();
  index_.clear();
  const std::vector<BodyReach> no_reach(world.bodies.size());
  double excess = 0.0;
  detect(world, no_reach, excess);
  return find_contacts(world);
}

const std::vector<collision::Contact>& PositionUpdate::find_contacts(const World& world) {
  contacts_.clear();
  poses_.resize(world.bodies.size());
  for (size_t i = 0; i < world.bodies.size(); ++i) poses_[i] = world.bodies[i].pose();
  for (const ClosePair& pair : pairs_) {
    const collision::PartPair& pp = pair.parts;
    collision::find_contact_points(collision::place(world, poses_, pp.body_a, pp.part_a),
                                   collision::place(world, poses_, pp.body_b, pp.part_b), pair.plane,
                                   world.settings.solver.contact_tolerance, contact_scratch_, contacts_);
  }
  return contacts_;
}

}  // namespace oba
