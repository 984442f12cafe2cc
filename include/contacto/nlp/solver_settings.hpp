#pragma once
// IPOPT options used by solve(): every option contacto sets is a field here. Defaults are quiet.
#include <map>
#include <optional>
#include <string>

namespace contacto::nlp {

enum class HessianMode { Exact, LimitedMemory };
enum class MuStrategy { Monotone, Adaptive };

struct SolverSettings {
  double tolerance = 1e-8;              ///< IPOPT tol
  double acceptable_tolerance = 1e-6;   ///< IPOPT acceptable_tol
  int max_iterations = 3000;            ///< IPOPT max_iter (>= 0)
  double max_cpu_time = 1e6;            ///< IPOPT max_cpu_time, seconds (> 0)
  int print_level = 0;                  ///< IPOPT print_level 0..12 (0: silent; banner always off)
  HessianMode hessian = HessianMode::Exact;  ///< exact Hessian or L-BFGS (limited-memory)
  std::string linear_solver = "mumps";  ///< IPOPT linear_solver
  MuStrategy mu_strategy = MuStrategy::Monotone;
  /// Start from a previous primal-dual point (solve()'s warm_start argument) with IPOPT's
  /// warm_start_init_point = yes, small bound pushes and mu_init = warm_start_mu_init.
  bool warm_start = false;
  double warm_start_mu_init = 1e-6;
  /// IPOPT warm_start_{bound,slack_bound,mult_bound}_push and warm_start_{bound,slack_bound}_frac
  /// of a warm start (in (0, 0.5)). Empty: 1e-9 (the start kept as it is). The trajectory problem
  /// uses TrajectorySettings::default_warm_start_bound_push: its rounds add rows violated at the
  /// start, whose slacks and multipliers 1e-9 puts so close to their bounds that IPOPT needs a
  /// restoration phase (measured in docs/benchmarks.md "Whole trajectory solves").
  std::optional<double> warm_start_bound_push;
  /// IPOPT mu_init of a cold start (warm starts use warm_start_mu_init). Empty: the caller's
  /// default (IPOPT's 0.1 for nlp::solve; ForceOptimizationInput::default_mu_init for the force problem).
  std::optional<double> mu_init;
  /// IPOPT jac_d_constant / hessian_constant: the inequality Jacobian / the Hessian of the
  /// Lagrangian do not depend on x, so IPOPT evaluates them once (linear rows, quadratic cost:
  /// the force problem's exchange rounds set both).
  bool constant_inequality_jacobian = false;
  bool constant_hessian = false;
  /// IPOPT mumps_mem_percent: the extra workspace MUMPS reserves for pivoting [%]. Empty: IPOPT's
  /// default (1000). A small value avoids a large zeroed allocation per factorization (IPOPT
  /// enlarges it if MUMPS asks); the trajectory problem and the study commands use 10
  /// (TrajectorySettings::default_mumps_mem_percent, cli::StudyLimitOptions).
  std::optional<int> mumps_mem_percent;
  /// IPOPT slack_bound_push / slack_bound_frac: how far a slack starts inside its bound (empty:
  /// IPOPT's 1e-2). Small values keep a start that satisfies a constraint by less than that.
  std::optional<double> slack_bound_push, slack_bound_frac;
  /// IPOPT derivative_test: "none", "first-order", "second-order", "only-second-order".
  std::string derivative_test = "none";
  /// Any other IPOPT option by name; the value is parsed according to the option's registered
  /// type (number, integer, string). Applied last, so it overrides the fields above.
  std::map<std::string, std::string> extra_options;
};

}  // namespace contacto::nlp
