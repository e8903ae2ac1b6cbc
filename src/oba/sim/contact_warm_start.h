// Warm starts of the response stages across frames (issue #18): the last
// frame's solution of a stage's QP, remembered per contact, as a guess
// (x, y, z) for the first QP of the next frame (stage_qp.h's guess, which
// qp::polish_guess takes only when it checks out exactly).
//
// Contacts persist from frame to frame but not their place in a QP: bodies
// and contacts come and go, and a QP may hold one island's contacts or the
// whole world's. So nothing is keyed by an index into a QP. A contact is
// known by its pair of parts (collision::PartPair, global body ids) and by
// where it sits on body A (on B when A is the world): a pair's contact
// points are the corners of where its features meet, which move little
// while the pair rests, and lie a good part of a body apart. A contact of
// this frame takes the remembered contact of its pair nearest to it, if one
// lies within kMatchShare of the smaller body's diameter and has a block of
// the same shape; any other variable or row of the guess is 0. A match that
// is wrong only costs the guess's factorisations.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "oba/collision/broad_phase.h"
#include "oba/collision/contact_points.h"
#include "oba/qp/solver.h"
#include "oba/sim/stage_qp.h"
#include "oba/world/world.h"

namespace oba {

// Where one contact's variables and rows sit in a response QP: its own
// variables [first_var, first_var + vars) and the rows that involve only
// them and the bodies' [first_row, first_row + rows).
struct ContactBlock {
  int first_var = 0, vars = 0;
  int first_row = 0, rows = 0;
};

class ContactWarmStart {
 public:
  // A remembered contact may be this far from today's, relative to the
  // smaller diameter of its two bodies.
  static constexpr double kMatchShare = 0.1;

  // Replaces the memory by `result`'s blocks of each contact (`blocks[i]`
  // of `contacts[i]`).
  void remember(const World& world, std::span<const collision::Contact> contacts,
                std::span<const ContactBlock> blocks, const qp::Result& result);

  // Builds a guess for a QP of n variables and m rows whose contacts sit at
  // `blocks`, into the heads of x, y, z (sizes n, m, n; the buffers only
  // grow, qp::grown_head, so a guess like the last allocates nothing);
  // returns how many contacts were matched (0: no guess worth trying).
  int recall(const World& world, std::span<const collision::Contact> contacts, std::span<const ContactBlock> blocks,
             int n, int m, Eigen::VectorXd& x, Eigen::VectorXd& y, Eigen::VectorXd& z) const;

  void clear() {
    entries_.clear();
    values_.clear();
    backoff.reset();
  }

  // When the stage tries recall's guess (stage_qp.h).
  GuessBackoff backoff;

 private:
  // The memory is flat and its vectors only grow, so that remembering a
  // frame like the last allocates nothing: one entry per contact, sorted by
  // parts and then by the order of the contacts, whose values sit in
  // values_ (x, then z, then y).
  struct Entry {
    collision::PartPair parts;
    int order = 0;              // among the contacts remembered
    Vec3 local = Vec3::Zero();  // the contact point in its reference body's frame
    ContactBlock shape;         // only vars and rows are compared
    int first_value = 0;        // in values_
  };
  std::vector<Entry> entries_;
  std::vector<double> values_;
};

}  // namespace oba
