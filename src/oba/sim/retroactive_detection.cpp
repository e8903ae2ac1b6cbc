#include "oba/sim/retroactive_detection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "oba/sim/free_flight.h"
#include "oba/sim/response_bodies.h"

namespace oba {
namespace {

// A pair's search takes this many steps before it is queued again.
constexpr int kStepsPerSearch = 64;
// Narrow-phase queries one frame may spend on contact times.
constexpr int kQueryBudget = 1'000'000;

std::uint64_t key_of(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// Farthest point of a part from the body's centre of mass (the origin of
// body coordinates).
double reach_of(const ConvexPart& part) {
  if (part.is_sphere()) return part.center.norm() + part.radius;
  double r2 = 0.0;
  for (const Vec3& v : part.polyhedron.vertices()) r2 = std::max(r2, v.squaredNorm());
  return std::sqrt(r2);
}

// A bound of |ω| for the rest of the frame: |ω| = |R I⁻¹ Rᵀ l| ≤ λ_max(I⁻¹) |l|
// (the spectral norm, which rotation does not change), and l changes by at
// most |I α| per second (free_flight.h).
double omega_bound(const Body& b, double remaining) {
  if (!b.is_dynamic()) return 0.0;
  Eigen::SelfAdjointEigenSolver<Mat3> eigen;
  eigen.computeDirect(b.inv_inertia, Eigen::EigenvaluesOnly);
  return eigen.eigenvalues().maxCoeff() * (b.l.norm() + remaining * (b.inertia_world() * b.alpha).norm());
}

// The first s > 0 at which g + b s + c s² reaches 0, given g > 0; +∞ if it
// never does. Each branch avoids the cancellation of the textbook formula.
double first_root(double g, double b, double c) {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const double disc = b * b - 4.0 * c * g;
  if (disc < 0.0) return kNever;
  const double root = std::sqrt(disc);
  if (b <= 0.0) return root - b > 0.0 ? 2.0 * g / (root - b) : kNever;
  return c < 0.0 ? (b + root) / (-2.0 * c) : kNever;
}

double contact_normal_velocity(const World& w, const collision::Contact& c) {
  return c.n.dot(relative_contact_velocity(w, c));
}

// The box of a point's parabola x + v s + ½ a s² over s ∈ [0, h].
collision::Aabb parabola_box(const Vec3& x, const Vec3& v, const Vec3& a, double h) {
  collision::Aabb box{x, x};
  auto include = [&](double s) {
    const Vec3 p = x + v * s + 0.5 * s * s * a;
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  };
  include(h);
  for (int k = 0; k < 3; ++k) {
    if (a[k] == 0.0) continue;
    const double s = -v[k] / a[k];
    if (s > 0.0 && s < h) include(s);
  }
  return box;
}

}  // namespace

RetroactiveDetection::RetroactiveDetection(qp::Backend backend) : momentum_(backend) {}

Pose RetroactiveDetection::pose_at(const World& world, int body, double t) const {
  const Body& b = world.bodies[static_cast<size_t>(body)];
  const double h = t - body_time_[static_cast<size_t>(body)];
  if (!b.is_dynamic() || h == 0.0) return b.pose();
  return free_flight_target(b, h);
}

RetroactiveDetection::PlacedPair RetroactiveDetection::place(const World& world, Pair& pair, double t) {
  ++stats_.queries;
  const Part& pa = parts_[static_cast<size_t>(pair.part_a)];
  const Part& pb = parts_[static_cast<size_t>(pair.part_b)];
  const ConvexPart& ca = world.shape_of(world.bodies[static_cast<size_t>(pa.body)]).parts()[static_cast<size_t>(pa.part)];
  const ConvexPart& cb = world.shape_of(world.bodies[static_cast<size_t>(pb.body)]).parts()[static_cast<size_t>(pb.part)];
  PlacedPair placed{{collision::PlacedPart(ca, pose_at(world, pa.body, t), pa.body, pa.part),
                     collision::PlacedPart(cb, pose_at(world, pb.body, t), pb.body, pb.part)},
                    {}};
  placed.plane = collision::separating_plane(placed.parts[0], placed.parts[1], pair.cache, scratch_);
  return placed;
}

void RetroactiveDetection::sweep(const World& world, int body) {
  const Body& b = world.bodies[static_cast<size_t>(body)];
  const double t = body_time_[static_cast<size_t>(body)];
  for (const int i : parts_of(body)) {
    Part& p = parts_[static_cast<size_t>(i)];
    const ConvexPart& part = world.shape_of(b).parts()[static_cast<size_t>(p.part)];
    if (!b.is_dynamic()) {
      p.swept = collision::part_aabb(part, b.rotation(), b.x);
    } else {
      // The centre of mass's parabola, grown by how far the part reaches
      // from it in any orientation.
      p.swept = parabola_box(b.x, b.velocity(), b.a, frame_end_ - t);
      p.swept.lo.array() -= p.reach;
      p.swept.hi.array() += p.reach;
    }
    p.swept.lo.array() -= delta_;
    p.swept.hi.array() += delta_;
  }
}

bool RetroactiveDetection::candidates(const World& world, int part_a, int part_b) const {
  const int a = parts_[static_cast<size_t>(part_a)].body;
  const int b = parts_[static_cast<size_t>(part_b)].body;
  if (a == b || !takes_part_[static_cast<size_t>(a)] || !takes_part_[static_cast<size_t>(b)]) return false;
  return world.bodies[static_cast<size_t>(a)].is_dynamic() || world.bodies[static_cast<size_t>(b)].is_dynamic();
}

int RetroactiveDetection::pair_of(int part_a, int part_b) {
  if (parts_[static_cast<size_t>(part_a)].body > parts_[static_cast<size_t>(part_b)].body) std::swap(part_a, part_b);
  const auto [it, added] = pair_index_.try_emplace(key_of(part_a, part_b), static_cast<int>(pairs_.size()));
  if (added) {
    const auto [bodies, new_bodies] = body_pairs_.try_emplace(
        key_of(parts_[static_cast<size_t>(part_a)].body, parts_[static_cast<size_t>(part_b)].body),
        static_cast<int>(collided_.size()));
    if (new_bodies) collided_.push_back(0);
    pairs_.push_back(Pair{part_a, part_b, bodies->second, 0, {}});
  }
  return it->second;
}

void RetroactiveDetection::schedule(const World& world, int pair_index, double t0) {
  Pair& pair = pairs_[static_cast<size_t>(pair_index)];
  const int a = parts_[static_cast<size_t>(pair.part_a)].body;
  const int b = parts_[static_cast<size_t>(pair.part_b)].body;
  const Body& ba = world.bodies[static_cast<size_t>(a)];
  const Body& bb = world.bodies[static_cast<size_t>(b)];
  const double rotation_speed = omega_bound_[static_cast<size_t>(a)] * parts_[static_cast<size_t>(pair.part_a)].reach +
                                omega_bound_[static_cast<size_t>(b)] * parts_[static_cast<size_t>(pair.part_b)].reach;
  const Event base{0.0, pair_index, version_[static_cast<size_t>(a)], version_[static_cast<size_t>(b)], false};
  ++stats_.searches;

  const Vec3 da = (bb.is_dynamic() ? bb.a : Vec3::Zero()) - (ba.is_dynamic() ? ba.a : Vec3::Zero());
  const double v_min = world.settings.solver.hybrid_min_velocity;
  double t = t0;
  double threshold = 0.0;
  for (int step = 0; step < kStepsPerSearch; ++step) {
    // No contact point of the pair can approach faster than this along any
    // normal before the frame ends, so a collision it could still have is
    // slower than v_min and would be left to OBA: the search can stop.
    const Vec3 dv_now = velocity_at(bb, b, t) - velocity_at(ba, a, t);
    if (dv_now.norm() + da.norm() * (frame_end_ - t) + rotation_speed < v_min) return;
    if (stats_.queries >= kQueryBudget) {
      out_of_budget_ = true;
      return;
    }
    const PlacedPair placed = place(world, pair, t);
    const collision::SeparatingPlane& plane = placed.plane;
    ++stats_.steps;
    stats_.most_pair_steps = std::max(stats_.most_pair_steps, ++pair.steps);
    const double normal_velocity = plane.n.dot(dv_now);  // > 0: receding
    const double normal_acceleration = plane.n.dot(da);
    if (step == 0) {
      // Overlapping already: nothing RD can do that OBA does not do better.
      if (plane.distance <= 0.0) return;
      // Resting, sliding or rolling contact: its contact points approach
      // along n no faster than this until the frame time, so a collision
      // along n would be slower than v_min, whatever the rotation bound
      // allows (collide() would leave it to OBA too). Searching on would
      // take steps of (d − δ/4)/μ with d below δ, and a rolling pair, whose
      // gap closes ever more slowly, ever smaller ones (the wedged cubes of
      // the Hybrid scene: up to a million steps a frame).
      if (plane.distance < delta_ &&
          contact_closing_speed(world, placed, t) + std::max(0.0, -normal_acceleration) * (frame_end_ - t) < v_min) {
        ++stats_.resting_pairs;
        return;
      }
      threshold = std::min(delta_, 0.5 * plane.distance);
    }
    if (plane.distance < threshold) {
      Event e = base;
      e.time = t;
      heap_.push_back(e);
      std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
      return;
    }
    // The lower bound of the gap, g(t + s) ≥ d + n·Δv s + ½ n·Δa s² − ρ s,
    // reaches the threshold's half no earlier than this; past the frame
    // time the pair cannot touch in this frame.
    t += first_root(plane.distance - 0.5 * threshold, normal_velocity - rotation_speed, 0.5 * normal_acceleration);
    if (!(t < frame_end_)) return;
  }
  Event e = base;
  e.time = t;
  e.recheck = true;
  heap_.push_back(e);
  std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
}

Vec3 RetroactiveDetection::velocity_at(const Body& b, int body, double t) const {
  if (!b.is_dynamic()) return Vec3::Zero();
  return b.velocity() + (t - body_time_[static_cast<size_t>(body)]) * b.a;
}

Vec3 RetroactiveDetection::point_velocity_at(const World& world, int body, double t, const Vec3& q) const {
  const Body& b = world.bodies[static_cast<size_t>(body)];
  if (!b.is_dynamic()) return Vec3::Zero();
  // On the free trajectory: l grows by I α per second (free_flight.h), and
  // ω = R I⁻¹ Rᵀ l at the pose of time t.
  const Pose pose = pose_at(world, body, t);
  const Mat3 r = pose.orientation.toRotationMatrix();
  const Vec3 l = b.l + (t - body_time_[static_cast<size_t>(body)]) * (b.inertia_world() * b.alpha);
  const Vec3 omega = r * (b.inv_inertia * (r.transpose() * l));
  return velocity_at(b, body, t) + omega.cross(q - pose.position);
}

double RetroactiveDetection::contact_closing_speed(const World& world, const PlacedPair& placed, double t) {
  const int a = placed.parts[0].body;
  const int b = placed.parts[1].body;
  // The closest points, and the contact points of section 3.2's rule.
  double closing = -placed.plane.n.dot(point_velocity_at(world, b, t, placed.plane.point_b) -
                                       point_velocity_at(world, a, t, placed.plane.point_a));
  contacts_.clear();
  collision::find_contact_points(placed.parts[0], placed.parts[1], placed.plane,
                                 world.settings.solver.contact_tolerance, contact_scratch_, contacts_);
  for (const collision::Contact& c : contacts_) {
    closing = std::max(closing, -c.n.dot(point_velocity_at(world, b, t, c.point) - point_velocity_at(world, a, t, c.point)));
  }
  return std::max(0.0, closing);
}

void RetroactiveDetection::schedule_body(const World& world, int body, double t0, int skip) {
  for (const int i : parts_of(body)) {
    for (int j = 0; j < static_cast<int>(parts_.size()); ++j) {
      if (parts_[static_cast<size_t>(j)].body == skip || !candidates(world, i, j)) continue;
      if (!parts_[static_cast<size_t>(i)].swept.overlaps(parts_[static_cast<size_t>(j)].swept)) continue;
      const int pair = pair_of(i, j);
      if (sees(pair)) schedule(world, pair, t0);
    }
  }
}

RetroactiveDetection::BodyState RetroactiveDetection::state_of(const World& world, int body) const {
  const Body& b = world.bodies[static_cast<size_t>(body)];
  return {b.x, b.p, b.l, b.q, body_time_[static_cast<size_t>(body)]};
}

void RetroactiveDetection::restore(World& world, int body, const BodyState& s) {
  Body& b = world.bodies[static_cast<size_t>(body)];
  b.x = s.x;
  b.q = s.q;
  b.p = s.p;
  b.l = s.l;
  body_time_[static_cast<size_t>(body)] = s.time;
}

void RetroactiveDetection::advance(World& world, int body, double t) {
  Body& b = world.bodies[static_cast<size_t>(body)];
  const double h = t - body_time_[static_cast<size_t>(body)];
  if (!b.is_dynamic() || h <= 0.0) return;
  advance_free_flight(b, h);
  body_time_[static_cast<size_t>(body)] = t;
}

void RetroactiveDetection::collide(World& world, const Event& e) {
  Pair& pair = pairs_[static_cast<size_t>(e.pair)];
  const int a = parts_[static_cast<size_t>(pair.part_a)].body;
  const int b = parts_[static_cast<size_t>(pair.part_b)].body;
  // Both bodies go to the time of contact; if the pair turns out not to
  // collide they go back, so that a body RD leaves alone ends the frame with
  // the very arithmetic of free flight (bit for bit pure OBA).
  const BodyState saved_a = state_of(world, a), saved_b = state_of(world, b);
  advance(world, a, e.time);
  advance(world, b, e.time);
  const PlacedPair placed = place(world, pair, e.time);
  contacts_.clear();
  collision::find_contact_points(placed.parts[0], placed.parts[1], placed.plane,
                                 world.settings.solver.contact_tolerance, contact_scratch_, contacts_);

  int& count = collided_[static_cast<size_t>(pair.bodies)];
  int deepest = -1;
  double v_minus = 0.0;
  for (size_t k = 0; k < contacts_.size(); ++k) {
    const double v = contact_normal_velocity(world, contacts_[k]);
    if (deepest < 0 || v < v_minus) {
      deepest = static_cast<int>(k);
      v_minus = v;
    }
  }
  // Slower than v_min, or not approaching at all: the pair stops seeing each
  // other, and the position update takes over (section 3.5).
  if (deepest < 0 || -v_minus <= 0.0 || -v_minus < world.settings.solver.hybrid_min_velocity) {
    restore(world, a, saved_a);
    restore(world, b, saved_b);
    count = -1;
    ++stats_.blinded_pairs;
    return;
  }

  const MomentumUpdateStats impulse = momentum_.apply(world, contacts_, {});
  stats_.qps += impulse.qps;
  stats_.warnings += impulse.warnings;
  ++stats_.events;
  collisions_.push_back({e.time, a, b, static_cast<int>(contacts_.size()), v_minus,
                         contact_normal_velocity(world, contacts_[static_cast<size_t>(deepest)])});
  if (++count >= world.settings.solver.hybrid_max_collisions) {
    count = -1;
    ++stats_.blinded_pairs;
  }

  // New velocities: new trajectories for the rest of the frame.
  for (int body : {a, b}) {
    if (!world.bodies[static_cast<size_t>(body)].is_dynamic()) continue;
    ++version_[static_cast<size_t>(body)];
    omega_bound_[static_cast<size_t>(body)] = omega_bound(world.bodies[static_cast<size_t>(body)], frame_end_ - e.time);
    sweep(world, body);
  }
  schedule_body(world, a, e.time, -1);
  schedule_body(world, b, e.time, a);
}

void RetroactiveDetection::update_layout(const World& world) {
  const size_t n = world.bodies.size();
  bool same = layout_.size() == n;
  for (size_t i = 0; same && i < n; ++i) same = layout_[i] == world.bodies[i].shape;
  // The pairs of parts met in earlier frames are kept with their caches; a
  // table grown far past what a frame uses (bodies that met long ago) is
  // dropped, so that it stays in proportion to the scene.
  if (!same || pairs_.size() > 4 * static_cast<size_t>(stats_.pairs) + 4096) {
    pairs_.clear();
    pair_index_.clear();
    body_pairs_.clear();
    collided_.clear();
  }
  if (same) return;
  layout_.resize(n);
  parts_.clear();
  first_part_.resize(n + 1);
  for (size_t i = 0; i < n; ++i) {
    layout_[i] = world.bodies[i].shape;
    first_part_[i] = static_cast<int>(parts_.size());
    const std::vector<ConvexPart>& parts = world.shape_of(world.bodies[i]).parts();
    for (size_t k = 0; k < parts.size(); ++k) {
      parts_.push_back(Part{static_cast<int>(i), static_cast<int>(k), reach_of(parts[k]), {}});
    }
  }
  first_part_[n] = static_cast<int>(parts_.size());
}

RetroactiveStats RetroactiveDetection::run(World& world, double dt, PositionTargets& targets) {
  const auto start = std::chrono::steady_clock::now();
  update_layout(world);
  stats_ = RetroactiveStats{};
  const size_t n = world.bodies.size();
  frame_end_ = dt;
  delta_ = 0.5 * world.settings.solver.contact_tolerance;
  out_of_budget_ = false;
  collisions_.clear();
  std::fill(collided_.begin(), collided_.end(), 0);
  for (Pair& p : pairs_) p.steps = 0;
  heap_.clear();
  body_time_.assign(n, 0.0);
  version_.assign(n, 0);
  takes_part_.assign(n, 0);
  omega_bound_.assign(n, 0.0);
  start_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Body& b = world.bodies[i];
    start_[i] = b.pose();
    takes_part_[i] = b.kind != BodyKind::kAnimated;
    omega_bound_[i] = omega_bound(b, dt);
  }
  for (const Joint& j : world.joints) {
    takes_part_[static_cast<size_t>(j.body_a)] = 0;
    if (j.body_b >= 0) takes_part_[static_cast<size_t>(j.body_b)] = 0;
  }
  for (size_t i = 0; i < n; ++i) sweep(world, static_cast<int>(i));

  // The pairs whose swept boxes meet: sweep and prune along x, then each
  // pair's first contact.
  order_.resize(parts_.size());
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(), [&](int i, int j) {
    const double xi = parts_[static_cast<size_t>(i)].swept.lo.x();
    const double xj = parts_[static_cast<size_t>(j)].swept.lo.x();
    return xi != xj ? xi < xj : i < j;
  });
  for (size_t oi = 0; oi < order_.size(); ++oi) {
    const Part& pi = parts_[static_cast<size_t>(order_[oi])];
    for (size_t oj = oi + 1; oj < order_.size(); ++oj) {
      const Part& pj = parts_[static_cast<size_t>(order_[oj])];
      if (pj.swept.lo.x() > pi.swept.hi.x()) break;
      if (!pi.swept.overlaps(pj.swept) || !candidates(world, order_[oi], order_[oj])) continue;
      const int pair = pair_of(order_[oi], order_[oj]);
      if (sees(pair)) schedule(world, pair, 0.0);
    }
  }

  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const Event e = heap_.back();
    heap_.pop_back();
    const Pair& pair = pairs_[static_cast<size_t>(e.pair)];
    const int a = parts_[static_cast<size_t>(pair.part_a)].body;
    const int b = parts_[static_cast<size_t>(pair.part_b)].body;
    if (e.version_a != version_[static_cast<size_t>(a)] || e.version_b != version_[static_cast<size_t>(b)]) continue;
    if (!sees(e.pair)) continue;
    if (e.recheck) {
      schedule(world, e.pair, e.time);
    } else {
      collide(world, e);
    }
  }
  if (out_of_budget_) ++stats_.warnings;

  // The rest of each trajectory; the poses at the frame time are the targets.
  for (size_t i = 0; i < n; ++i) {
    Body& b = world.bodies[i];
    if (!b.is_dynamic()) continue;
    advance(world, static_cast<int>(i), dt);
    targets.pose[i] = b.pose();
    b.x = start_[i].position;
    b.q = start_[i].orientation;
  }
  stats_.pairs = static_cast<int>(std::count_if(pairs_.begin(), pairs_.end(), [](const Pair& p) { return p.steps > 0; }));
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats_;
}

}  // namespace oba
