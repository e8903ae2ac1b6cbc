#include "oba/sim/stage_qp.h"

namespace oba {

int solve_stage_qp(qp::Solver& solver, std::unique_ptr<qp::Solver>& fallback, QpLog* log,
                   const qp::Problem& problem, const StageQpOptions& options, qp::Result& result) {
  int qps = 0;
  const auto solve_with = [&](qp::Solver& s) {
    solve_polished(s, problem, result, options.stalled_gap);
    ++qps;
    if (log != nullptr) log->add(options.stage, problem, options.pairs, result);
  };
  if (options.guess_x != nullptr &&
      qp::polish_guess(problem, options.guess_x->head(problem.num_variables()),
                       options.guess_y->head(problem.num_constraints()),
                       options.guess_z->head(problem.num_variables()), result)) {
    if (log != nullptr) log->add(options.stage, problem, options.pairs, result);
    return 1;
  }
  const bool warm = options.warm_x != nullptr;
  if (warm) solver.set_warm_start(*options.warm_x, *options.warm_y, *options.warm_z);
  solve_with(solver);
  if (stage_failed(result) && warm) solve_with(solver);
  const bool final_answer = options.infeasibility_is_final && result.status == qp::Status::PrimalInfeasible;
  if (stage_failed(result) && !final_answer && fallback_worthwhile(problem)) {
    // A fallback that neither solves nor proves infeasibility leaves the
    // interior-point method's last iterate as the answer: the position
    // update may still step to it (PositionUpdate::feasible_point).
    qp::Result primary = std::move(result);
    solve_with(fallback_solver(fallback));
    if (stage_failed(result) && result.status != qp::Status::PrimalInfeasible) result = std::move(primary);
  }
  return qps;
}

}  // namespace oba
