// The momentum update (section 3.2.1): one QP over all contacts of the frame
// that finds the impulses and the new velocities.
//
// Variables: per body in contact, v and ω; per contact, the impulse j and the
// normal velocity v⁺ after all impulses; per joint, its attachment impulse.
// Rows:
//   m v_b − Σ_B j + Σ_A j = p⁻_b,  I ω_b − Σ_B r×j + Σ_A r×j = l⁻_b   (18, 19)
//     (j acts positively on B, negatively on A; r = q − x)
//   v⁺ = n·((v_b + ω_b × r_b) − (v_a + ω_a × r_a))                    (17)
//   u_h·j ≥ 0, u_h = μ cos(π/8) n + cos(πh/4) nx + sin(πh/4) ny        (15, 16)
//   v⁺ ≥ 0 if v⁻ ≥ 0, else v⁺ ≥ −ε v⁻                                   (20)
//     (ε = 0 below SolverSettings::restitution_threshold, so that the
//     velocity gravity adds in one frame does not make resting bodies hop)
//   joints: relative velocity of the common point = 0 (section 3.3)
// Objective: the kinetic energy ½ Σ m|v|² + ωᵀ I ω.
//
// Frictionless contacts (μ = 0) take j = λ n, λ ≥ 0, exactly. Static and
// animated bodies enter with their given velocities as constants.
//
// The contact step must never create energy, yet simultaneous impulses at
// several contacts of one spinning body can: bounces (ε > 0) by demanding
// more than the body has, and friction by pushing at contacts that were
// receding. When the kinetic energy would rise (by more than that of the
// bodies moving at kStaticVelocity: the rounding of a pile at rest), the
// impact is solved again plastic (ε = 0; skipped when nothing bounced), and
// if it still rises, plastic and frictionless: that QP
// projects the velocities onto the cone of non-approaching ones, which never
// lengthens them when the other bodies are static (docs/contact-response.md).
// When the bounce rule cannot be met (a body jammed between two surfaces
// cannot recede from both), the QP is solved again with ε = 0, then with the
// bounce rows made soft by a steeply penalised slack, and the fallback is
// counted as a warning.
//
// The first QP of a frame is first tried from the last frame's solution,
// carried per contact (contact_warm_start.h): at rest the same contacts
// stop with v⁺ = 0 frame after frame.
//
// The QP keeps the paper's variables: eliminating v⁺, the velocities (a QP
// over the impulses with the Delassus matrix as Hessian), or the cone's rows
// (its edges as variables) made it no cheaper for the interior-point method
// (docs/contact-response.md has the measurements).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "oba/qp/problem_builder.h"
#include "oba/qp/solver.h"
#include "oba/sim/contact_warm_start.h"
#include "oba/sim/friction_cone.h"
#include "oba/sim/qp_log.h"
#include "oba/sim/response_bodies.h"
#include "oba/world/world.h"

namespace oba {

struct MomentumUpdateStats {
  int collisions = 0;  // contacts with v⁻ < 0
  int qps = 0;
  int warnings = 0;
  int energy_limited = 0;  // solves redone plastic or frictionless because energy would rise
  double kinetic_before = 0.0;  // of the bodies in the QP
  double kinetic_after = 0.0;
  double seconds = 0.0;

  // Adds another update's figures (the islands' of one frame).
  MomentumUpdateStats& operator+=(const MomentumUpdateStats& o) {
    collisions += o.collisions;
    qps += o.qps;
    warnings += o.warnings;
    energy_limited += o.energy_limited;
    kinetic_before += o.kinetic_before;
    kinetic_after += o.kinetic_after;
    seconds += o.seconds;
    return *this;
  }
};

class MomentumUpdate {
 public:
  explicit MomentumUpdate(qp::Backend backend);

  // Replaces the momenta p, l of the bodies in contact by their values after
  // the impulses, with the attachment impulses of all the world's joints.
  MomentumUpdateStats apply(World& world, std::span<const collision::Contact> contacts) {
    return apply(world, contacts, world.joints);
  }
  // The same with the attachment impulses of `joints` only (none: a single
  // collision of retroactive detection, whose bodies have no joints).
  MomentumUpdateStats apply(World& world, std::span<const collision::Contact> contacts,
                            std::span<const Joint> joints);

  // The impulse of each contact of the last call (zero if it failed).
  const std::vector<Vec3>& impulses() const { return impulses_; }

  // Records every QP solved from now on into `log` (nullptr: none).
  void set_log(QpLog* log) { log_ = log; }

  // Forgets the last frame's solution (the warm start of the next frame's
  // first QP), as a fresh simulation would have it.
  void reset_warm_start() { memory_.clear(); }

 private:
  enum class Bounce { kRestitution, kPlastic, kFrictionless, kSoft };
  // Builds the QP of `bounce`; returns whether some contact bounces (ε > 0).
  bool build(const World& world, std::span<const collision::Contact> contacts, std::span<const Joint> joints,
             Bounce bounce);

  std::unique_ptr<qp::Solver> solver_;
  std::unique_ptr<qp::Solver> fallback_;  // Clp, made when a solve fails (stage_qp.h)
  QpLog* log_ = nullptr;
  qp::ProblemBuilder builder_;
  qp::Problem problem_;
  qp::Result result_;  // the last solve's, kept for its storage (qp/storage.h)
  Eigen::VectorXd px_;  // P x of the energy test, in its head
  ResponseBodies bodies_;
  std::vector<double> v_minus_;
  std::vector<Vec3> impulses_;
  std::vector<int> impulse_var_;  // first of the three impulse variables of each contact
  std::vector<ContactBlock> blocks_;  // j, v⁺ and their rows, per contact
  ContactWarmStart memory_;           // the last frame's solution, per contact
  Eigen::VectorXd guess_x_, guess_y_, guess_z_;
};

}  // namespace oba
