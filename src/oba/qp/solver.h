// The interface every QP backend implements, with its settings and result.
//
// Status and errors are kept apart (as OSQP does): a solve that ends at an
// iteration limit, or finds the problem infeasible, gives a Result with that
// Status for the caller to act on (the position update rolls back on
// PrimalInfeasible, paper Table 1); a malformed Problem throws
// std::invalid_argument before any work is done.
#pragma once

#include "oba/qp/problem.h"

#include <memory>
#include <string_view>

namespace oba::qp {

enum class Status {
  Optimal,           ///< the tolerances of Settings are met
  PrimalInfeasible,  ///< no x satisfies the constraints (a Farkas certificate was found)
  DualInfeasible,    ///< the objective is unbounded below on the feasible set
  IterationLimit,    ///< Settings::max_iterations or time_limit reached first, or the iterates stalled
  NumericalFailure,  ///< the linear algebra broke down; the result is not trustworthy
};

std::string_view to_string(Status status);

/// How the interior-point method factors its Newton system (kkt_system.h):
/// the quasi-definite LDLᵀ of the whole KKT matrix (any problem), or the
/// Cholesky of the normal equations (problems of short rows: the stage QPs).
enum class LinearSystem { QuasiDefinite, NormalEquations };

struct Settings {
  /// Relative primal residual: ‖constraint violation‖∞ / max(1, ‖Ax‖∞, ‖x‖∞, ‖finite bounds‖∞).
  double eps_primal = 1e-9;
  /// Relative dual residual: ‖Px + q − Aᵀy − z‖∞ / max(1, ‖Px‖∞, ‖q‖∞, ‖Aᵀy‖∞, ‖z‖∞).
  double eps_dual = 1e-9;
  /// Relative duality gap |primal − dual objective| / max(1, |primal|, |dual|).
  double eps_gap = 1e-9;
  /// Tolerance of the infeasibility certificates (relative to their own size).
  double eps_infeasible = 1e-9;
  int max_iterations = 200;
  /// Stop early (IterationLimit) after this many iterations in a row that
  /// meet `stall_accuracy` on all three relative measures but do not cut
  /// the worst ratio of a measure to its eps_ tolerance by a tenth: the
  /// tolerances are then below what rounding lets the iterates reach. 0
  /// never stops early.
  int stall_iterations = 0;
  double stall_accuracy = 1e-9;
  double time_limit_seconds = 1e30;
  LinearSystem linear_system = LinearSystem::QuasiDefinite;
  bool verbose = false;
};

/// Residuals of a candidate solution (x, y, z), measured on the original,
/// unscaled problem, so that both backends are judged the same way.
struct Residuals {
  double primal = 0.0;  ///< ‖constraint violation of x‖∞ (rows and bounds)
  double dual = 0.0;    ///< max(‖Px + q − Aᵀy − z‖∞, size of multipliers of the wrong sign)
  double primal_relative = 0.0;
  double dual_relative = 0.0;
  double gap_relative = 0.0;
  double primal_objective = 0.0;
  double dual_objective = 0.0;
};

/// Sign convention of the duals, shared by all backends: stationarity reads
/// Px + q − Aᵀy − z = 0, with y_i ≥ 0 when row i is at its lower bound and
/// y_i ≤ 0 at its upper bound; likewise z for the variable bounds.
Residuals compute_residuals(const Problem& problem, Eigen::Ref<const Eigen::VectorXd> x,
                            Eigen::Ref<const Eigen::VectorXd> y, Eigen::Ref<const Eigen::VectorXd> z);

/// The products Px, Ax and Aᵀy of compute_residuals, in the heads of buffers
/// that only grow: a caller that keeps one computes residuals of QPs of any
/// size without allocating once it has met the largest.
struct ResidualScratch {
  Eigen::VectorXd px, ax, aty;
};

/// The same residuals, the products in `scratch`.
Residuals compute_residuals(const Problem& problem, Eigen::Ref<const Eigen::VectorXd> x,
                            Eigen::Ref<const Eigen::VectorXd> y, Eigen::Ref<const Eigen::VectorXd> z,
                            ResidualScratch& scratch);

/// A solve's answer. The vectors keep their storage from one solve to the
/// next (storage.h): a caller that keeps its Result and hands it to every
/// solve stops allocating once it has met the largest QP.
struct Result {
  Status status = Status::NumericalFailure;
  Vector x;  ///< primal solution (n)
  Vector y;  ///< row duals (m)
  Vector z;  ///< variable-bound duals (n)
  double objective = 0.0;  ///< ½xᵀPx + qᵀx + r at x
  Residuals residuals;
  int iterations = 0;
  double seconds = 0.0;

  /// The state a backend starts a solve from: x and z zero of size n, y
  /// zero of size m, every other field its default.
  void reset(Eigen::Index n, Eigen::Index m);
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;

  /// Solves `problem` into `result`, whose earlier contents are replaced
  /// (its storage is reused); throws std::invalid_argument if the problem
  /// is malformed.
  virtual void solve(const Problem& problem, Result& result) = 0;

  /// The same into a fresh Result, for callers that solve once.
  Result solve(const Problem& problem) {
    Result result;
    solve(problem, result);
    return result;
  }

  /// Offers a starting point for the next solve (for instance the last
  /// solution, when the problem changed a little). Backends may ignore it;
  /// the answer must not depend on it beyond the tolerances.
  virtual void set_warm_start(Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<const Eigen::VectorXd> y,
                              Eigen::Ref<const Eigen::VectorXd> z) = 0;

  Settings settings;
};

enum class Backend { Clp, Oba };

/// "clp" / "oba" -> Backend; throws std::invalid_argument otherwise.
Backend parse_backend(std::string_view name);

std::unique_ptr<Solver> make_solver(Backend backend, const Settings& settings = {});

}  // namespace oba::qp
