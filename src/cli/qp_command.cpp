// `oba qp solve FILE.qps [--backend clp|oba] [--json]`: replays a QP (for
// example one dumped by a stage) and prints status, objective, residuals,
// iterations and time. Exit code 0 when the status is optimal, kExitFailure for
// any other status, kExitBadInput when the file cannot be read.
#include "cli/commands.h"

#include "oba/qp/qps.h"
#include "oba/qp/solver.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

namespace oba::cli {

namespace {

struct QpSolveOptions {
  std::string file;
  std::string backend = "oba";
  bool json = false;
  qp::Settings settings;
};

int run_qp_solve(const QpSolveOptions& options) {
  qp::Problem problem;
  try {
    problem = qp::read_qps_file(options.file);
  } catch (const qp::QpsError& e) {
    std::cerr << "oba qp solve: " << e.what() << "\n";
    return kExitBadInput;
  }
  qp::Result result;
  try {
    auto solver = qp::make_solver(qp::parse_backend(options.backend), options.settings);
    result = solver->solve(problem);
  } catch (const std::invalid_argument& e) {
    std::cerr << "oba qp solve: " << options.file << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  const qp::Residuals& r = result.residuals;
  if (options.json) {
    nlohmann::json out = {{"file", options.file},
                          {"backend", options.backend},
                          {"status", std::string(qp::to_string(result.status))},
                          {"objective", result.objective},
                          {"primal_residual", r.primal},
                          {"dual_residual", r.dual},
                          {"primal_residual_relative", r.primal_relative},
                          {"dual_residual_relative", r.dual_relative},
                          {"gap_relative", r.gap_relative},
                          {"iterations", result.iterations},
                          {"seconds", result.seconds},
                          {"variables", problem.num_variables()},
                          {"constraints", problem.num_constraints()}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("problem     %s (%d variables, %d constraints)\n", options.file.c_str(), problem.num_variables(),
                problem.num_constraints());
    std::printf("backend     %s\n", options.backend.c_str());
    std::printf("status      %s\n", std::string(qp::to_string(result.status)).c_str());
    std::printf("objective   %.12g\n", result.objective);
    std::printf("residuals   primal %.3e (relative %.3e), dual %.3e (relative %.3e), gap %.3e relative\n", r.primal,
                r.primal_relative, r.dual, r.dual_relative, r.gap_relative);
    std::printf("iterations  %d\n", result.iterations);
    std::printf("time        %.6f s\n", result.seconds);
  }
  return result.status == qp::Status::Optimal ? kExitOk : kExitFailure;
}

}  // namespace

void add_qp_command(CLI::App& app, int& exit_code) {
  CLI::App* qp_app = app.add_subcommand("qp", "Quadratic programs: replay and inspect QPS files");
  qp_app->require_subcommand(1);
  auto options = std::make_shared<QpSolveOptions>();
  CLI::App* solve = qp_app->add_subcommand(
      "solve", "Solve a QPS file and print status, objective, residuals, iterations and time "
               "(exit 0 if optimal, 1 for any other status, 3 for an unreadable file)");
  solve->add_option("file", options->file, "QPS file (free MPS with QUADOBJ)")->required();
  solve->add_option("--backend", options->backend, "clp or oba")
      ->check(CLI::IsMember({"clp", "oba"}))
      ->capture_default_str();
  solve->add_flag("--json", options->json, "print one JSON object instead of text");
  solve->add_option("--eps", options->settings.eps_primal,
                    "relative tolerance on primal residual, dual residual and gap")
      ->capture_default_str();
  solve->add_option("--max-iterations", options->settings.max_iterations, "most iterations of the solver")
      ->capture_default_str();
  solve->add_option("--time-limit", options->settings.time_limit_seconds, "seconds");
  solve->add_flag("--verbose", options->settings.verbose, "print the solver's iterations on stderr");
  solve->callback([options, &exit_code] {
    options->settings.eps_dual = options->settings.eps_primal;
    options->settings.eps_gap = options->settings.eps_primal;
    exit_code = run_qp_solve(*options);
  });
}

}  // namespace oba::cli
