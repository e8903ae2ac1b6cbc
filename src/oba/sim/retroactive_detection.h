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
//   normal n. The gap g = min_B n·q − max_A n·q is a lower bound of the
//   distance for any fixed n. Translation moves it by exactly
//   n·(Δv s + ½ Δa s²) (both centres of mass follow their parabolas), and
//   rotation moves each support point along n by at most ω̄ r per second
//   (ω̄ bounds |ω| there, r is the part's reach from its body's centre of
//   mass), so
//     g(t + s) ≥ g(t) + n·Δv s + ½ n·Δa s² − (ω̄_A r_A + ω̄_B r_B) s.
//   Each step goes to the first root of the right-hand side less δ/2, so the
//   gap never falls below δ/2; the contact time is the first step whose
//   distance is below δ = ½ contact_tolerance, so the contact points at that
//   moment are those of section 3.2's rule. No root before the frame time:
//   the pair cannot touch in this frame and its search ends. A pair that
//   starts closer than δ (it has just collided) waits for its distance to
//   halve first.
// - A pair in resting, sliding or rolling contact (closer than δ at the
//   start of its search, its contact points closing along n slower than
//   v_min, with what n·Δa adds until the frame time) is the position
//   update's for the frame, as collide() would make it: a collision there
//   is slower than v_min.
// - RD sees dynamic bodies against dynamic and static ones. Animated bodies
//   (paths need not be physical, nor their speed between keys bounded) and
//   bodies with joints are left to the OBA position update, which handles
//   both exactly.
// - A pair overlapping at the start of its search is OBA's too.
// - Each pair's search takes at most 64 steps before it is queued again as a
//   re-check at the time it reached, so one grazing pair cannot stall the
//   others; after 1,000,000 narrow-phase queries in one frame RD stops with a
//   warning and every remaining pair is left to OBA.
// - Memory: parts, pairs (with their narrow-phase caches) and the maps
//   between them live across frames; per frame, only the counts are
//   cleared. They are rebuilt when the bodies or their shapes change, on
//   reset_caches(), and when the pairs kept grow past four times those a
//   frame searches plus 4,096 (docs/hybrid.md).
#pragma once

#include <array>
#include <cstdint>
#include <ranges>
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

// Where one run's work went: a search is one call of the contact-time search
// of a pair of parts (up to 64 steps), a step one narrow-phase query in it.
struct RetroactiveStats {
  int events = 0;           // collisions resolved by an impulse
  int blinded_pairs = 0;    // pairs of bodies that stopped seeing each other
  int searches = 0;         // contact-time searches (first ones and re-checks)
  int steps = 0;            // conservative-advancement steps of those searches
  int most_pair_steps = 0;  // the most steps one pair of parts took
  int resting_pairs = 0;    // searches that found the pair in resting, sliding or rolling contact
  int pairs = 0;            // pairs of parts that took at least one step
  int queries = 0;          // narrow-phase queries: the steps and the collisions' own
  int qps = 0;              // momentum QPs of the collisions' impulses
  int warnings = 0;         // the query budget ran out, or a collision's momentum QP failed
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
  // The statistics of the last run.
  const RetroactiveStats& stats() const { return stats_; }

  // Forgets the parts and pairs kept from earlier frames (bodies were added
  // or removed); the next run builds them anew.
  void reset() {
    layout_.clear();
    momentum_.reset_warm_start();
  }

  void set_log(QpLog* log) { momentum_.set_log(log); }

 private:
  struct Part {
    int body = -1, part = -1;
    double reach = 0.0;     // farthest point of the part from its body's centre of mass
    collision::Aabb swept;  // holds the part over what is left of the frame
  };
  struct Pair {
    int part_a = -1, part_b = -1;  // indices into parts_, part_a's body < part_b's
    int bodies = -1;               // index into collided_
    int steps = 0;                 // this frame's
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
  // A pair's two parts at one time, and their separating plane.
  struct PlacedPair {
    std::array<collision::PlacedPart, 2> parts;  // part_a's first
    collision::SeparatingPlane plane;
  };

  // Builds parts_ anew, and forgets the pairs, when the bodies or their
  // shapes differ from the last run's.
  void update_layout(const World& world);
  // Body i's parts: [first_part_[i], first_part_[i + 1]) in parts_.
  auto parts_of(int body) const {
    return std::views::iota(first_part_[static_cast<size_t>(body)], first_part_[static_cast<size_t>(body) + 1]);
  }
  Pose pose_at(const World& world, int body, double t) const;
  // The pair at time t on the bodies' free trajectories (a body already
  // advanced to t is at its own pose); one narrow-phase query.
  PlacedPair place(const World& world, Pair& pair, double t);
  void sweep(const World& world, int body);
  void schedule(const World& world, int pair, double t0);
  // Reschedules every pair of `body` from t0, except those with `skip`.
  void schedule_body(const World& world, int body, double t0, int skip);
  // Whether RD may look at two parts at all (bodies that take part, not the
  // same, not both static).
  bool candidates(const World& world, int part_a, int part_b) const;
  int pair_of(int part_a, int part_b);
  // Whether the pair's bodies still see each other this frame.
  bool sees(int pair) const { return collided_[static_cast<size_t>(pairs_[static_cast<size_t>(pair)].bodies)] >= 0; }
  struct BodyState {
    Vec3 x, p, l;
    Quat q;
    double time;
  };
  BodyState state_of(const World& world, int body) const;
  void restore(World& world, int body, const BodyState& s);
  // Moves a dynamic body along its free trajectory to time t.
  void advance(World& world, int body, double t);
  void collide(World& world, const Event& e);
  // Velocity of a body's centre of mass at time t.
  Vec3 velocity_at(const Body& b, int body, double t) const;
  // Velocity at time t of the point of `body` at world position q.
  Vec3 point_velocity_at(const World& world, int body, double t, const Vec3& q) const;
  // How fast the pair's closest points and contact points approach along
  // their normals at time t (0 if none does).
  double contact_closing_speed(const World& world, const PlacedPair& placed, double t);

  MomentumUpdate momentum_;
  // Kept across frames (update_layout): the shape of every body, the parts
  // and pairs of parts, and the maps to the pairs and pairs of bodies.
  std::vector<int> layout_;
  std::vector<Part> parts_;
  std::vector<int> first_part_;  // per body, then parts_.size()
  std::vector<Pair> pairs_;
  std::unordered_map<std::uint64_t, int> pair_index_;   // part indices → pairs_
  std::unordered_map<std::uint64_t, int> body_pairs_;   // body indices → collided_
  // Per frame, cleared at its start.
  std::vector<int> collided_;  // per pair of bodies: collisions this frame (−1: blind)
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
  RetroactiveStats stats_;
  double frame_end_ = 0.0;
  double delta_ = 0.0;
  bool out_of_budget_ = false;
};

}  // namespace oba
