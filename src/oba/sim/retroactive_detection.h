// Retroactive detection (RD) for the hybrid of section 3.5: an event-driven
// integration from one frame time to the next, the classic loop of Figure 2.
//
// Bodies follow their Newtonian trajectories (free_flight.h, the frame's
// accelerations held constant). For every pair of convex parts that may meet
// within the frame, the first time of contact is found by conservative
// advancement; the earliest is resolved by a collision impulse over the
// contact points of that moment (the momentum QP of section 3.2.1 on that
// pair's contacts alone: Coulomb friction, restitution, never more energy),
// and the pairs of the two bodies are rescheduled. The modification of
// section 3.5: a pair of bodies that has collided c_max times in this frame,
// or collides with a normal velocity below v_min, no longer sees each other
// for the rest of the frame. At the frame time the bodies' poses, possibly
// overlapping, become the targets of the OBA position update; their momenta
// are the velocities before its impulses.
//
// Decisions where the paper is silent (docs/hybrid.md):
// - Time of contact: conservative advancement along the separating plane's
//   normal n. The gap min_B n·q − max_A n·q is a lower bound of the distance
//   for any fixed n, and it shrinks no faster than
//     μ = max(0, −n·Δv) + max(0, −n·Δa)(T − t) + ω̄_A r_A + ω̄_B r_B
//   over the rest of the frame (ω̄ bounds |ω| there, r is the part's reach
//   from its body's centre of mass). Stepping by (d − δ/2)/μ never lets the
//   gap fall below δ/2; the contact time is the first step whose distance is
//   below δ = ½ contact_tolerance, so the contact points at that moment are
//   those of section 3.2's rule. A pair that starts closer than δ (it has
//   just collided) waits for its distance to halve first.
// - RD sees dynamic bodies against dynamic and static ones. Animated bodies
//   (paths need not be physical, nor their speed between keys bounded) and
//   bodies with joints are left to the OBA position update, which handles
//   both exactly.
// - A pair overlapping at the start of its search is OBA's too.
// - Each pair's search takes at most 64 steps before it is queued again as a
//   re-check at the time it reached, so one grazing pair cannot stall the
//   others; after 1,000,000 narrow-phase queries in one frame RD stops with a
//   warning and every remaining pair is left to OBA.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "oba/collision/broad_phase.h"
#include "oba/collision/contact_points.h"
#include "oba/collision/separating_plane.h"
#include "oba/qp/solver.h"
#include "oba/sim/momentum_update.h"
#include "oba/sim/position_qp.h"
#include "oba/world/world.h"

namespace oba {

// One collision that RD resolved.
struct RetroactiveCollision {
  double time = 0.0;  // since the start of the frame, s
  int body_a = -1, body_b = -1;
  int contacts = 0;
  // The most negative normal velocity v⁻ over the contacts, and the normal
  // velocity v⁺ of that same contact after the impulse.
  double normal_velocity_before = 0.0;
  double normal_velocity_after = 0.0;
};

struct RetroactiveStats {
  int events = 0;          // collisions resolved by an impulse
  int blinded_pairs = 0;   // pairs of bodies that stopped seeing each other
  int queries = 0;         // narrow-phase queries of the contact-time search
  int warnings = 0;        // the query budget ran out
  double seconds = 0.0;
};

class RetroactiveDetection {
 public:
  explicit RetroactiveDetection(qp::Backend backend);

  // Integrates the dynamic bodies of `world` over `dt` with collisions as
  // above. On return each dynamic body's pose is unchanged, its momenta are
  // those at the frame time, and `targets` holds its pose at the frame time.
  // Bodies that took part in no collision get exactly the target and momenta
  // of free flight.
  RetroactiveStats run(World& world, double dt, PositionTargets& targets);

  // The collisions of the last run, in the order they were resolved.
  const std::vector<RetroactiveCollision>& collisions() const { return collisions_; }

  void set_log(QpLog* log) { momentum_.set_log(log); }

 private:
  struct Part {
    int body = -1, part = -1;
    double reach = 0.0;     // farthest point of the part from its body's centre of mass
    collision::Aabb swept;  // holds the part over what is left of the frame
  };
  struct Pair {
    int part_a = -1, part_b = -1;  // indices into parts_, part_a's body < part_b's
    collision::PairCache cache;
  };
  // A pair's next contact (or, when `recheck`, the time its search reached).
  struct Event {
    double time = 0.0;
    int pair = -1;
    std::uint32_t version_a = 0, version_b = 0;  // the bodies' versions when scheduled
    bool recheck = false;
    // Earliest first; ties in pair order, so the run is deterministic.
    bool operator>(const Event& o) const { return time != o.time ? time > o.time : pair > o.pair; }
  };

  Pose pose_at(const World& world, int body, double t) const;
  // The pair's two parts (part_a's first) at time t on their free
  // trajectories; a body already advanced to t is at its own pose.
  std::array<collision::PlacedPart, 2> placed_at(const World& world, const Pair& pair, double t) const;
  collision::SeparatingPlane plane_at(const World& world, Pair& pair, double t);
  void sweep(const World& world, int body);
  void schedule(const World& world, int pair, double t0);
  // Reschedules every pair of `body` from t0, except those with `skip`.
  void schedule_body(const World& world, int body, double t0, int skip);
  int pair_of(int part_a, int part_b);
  bool sees(const World& world, int part_a, int part_b) const;
  struct BodyState {
    Vec3 x, p, l;
    Quat q;
    double time;
  };
  BodyState state_of(const World& world, int body) const;
  void restore(World& world, int body, const BodyState& s);
  // Moves a dynamic body along its free trajectory to time t.
  void advance(World& world, int body, double t);
  void collide(World& world, const Event& e, RetroactiveStats& stats);
  // Velocity and acceleration of a body's centre of mass at time t.
  Vec3 velocity_at(const Body& b, int body, double t) const;

  MomentumUpdate momentum_;
  std::vector<Part> parts_;
  // Per body, its first entry in parts_, then parts_.size(): body i's parts
  // are [first_part_[i], first_part_[i + 1]).
  std::vector<int> first_part_;
  std::vector<Pair> pairs_;
  std::unordered_map<std::uint64_t, int> pair_index_;  // part indices → pairs_
  std::unordered_map<std::uint64_t, int> collided_;    // body pair → collisions this frame (−1: blind)
  std::vector<double> body_time_;
  std::vector<std::uint32_t> version_;
  std::vector<double> omega_bound_;  // per body: |ω| over the rest of the frame
  std::vector<char> takes_part_;     // per body: dynamic or static, no joint
  std::vector<Pose> start_;
  std::vector<Event> heap_;  // a min-heap by time
  std::vector<int> order_;   // parts by the low x of their swept boxes
  std::vector<RetroactiveCollision> collisions_;
  std::vector<collision::Contact> contacts_;
  collision::NarrowPhaseScratch scratch_;
  collision::ContactScratch contact_scratch_;
  double frame_end_ = 0.0;
  double delta_ = 0.0;
  int queries_ = 0;
  bool out_of_budget_ = false;
};

}  // namespace oba
