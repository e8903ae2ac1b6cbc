// A backend run in a child process, so that it cannot take the caller down.
//
// The stages fall back on Clp when the interior-point method fails a QP
// (sim/stage_qp.h). On such QPs Clp has aborted the process from inside (an
// assertion in its QP simplex, which its barrier's clean-up runs) and has
// run for minutes past its own time limit (docs/qp.md). IsolatedSolver
// forks, solves in the child with the wrapped backend and reads the result
// back through a pipe: a child that dies (a signal, or an exit() from inside
// the backend) gives NumericalFailure, one that outlives the wall-clock
// limit is killed and gives IterationLimit. The answer of a child that
// finishes is bit for bit the wrapped backend's. What the backend prints
// goes to standard error, so as not to mix into the caller's output.
// POSIX (fork, pipe, poll). Solves are serialised across the process (one
// child at a time), so islands on several threads may call it; fork copies
// only the calling thread, and the child runs the backend alone (glibc keeps
// malloc usable in a child forked from a threaded process).
#pragma once

#include "oba/qp/solver.h"

#include <memory>

namespace oba::qp {

class IsolatedSolver final : public Solver {
 public:
  /// `inner` solves in the child; `settings` start as its own and are
  /// passed on to it at every solve.
  IsolatedSolver(std::unique_ptr<Solver> inner, double wall_limit_seconds);

  std::string_view name() const override { return inner_->name(); }
  /// As the wrapped backend's solve, except that a crash or a hang of the
  /// child is a failed Result (x, y, z zero), and an exception thrown in
  /// the child is thrown again here (std::invalid_argument as itself, any
  /// other as std::runtime_error).
  void solve(const Problem& problem, Result& result) override;
  using Solver::solve;
  /// Passed on to the wrapped backend, whose copy in the child uses it.
  void set_warm_start(Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<const Eigen::VectorXd> y,
                      Eigen::Ref<const Eigen::VectorXd> z) override;

 private:
  std::unique_ptr<Solver> inner_;
  double wall_limit_seconds_;
};

}  // namespace oba::qp
