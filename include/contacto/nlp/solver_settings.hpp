#pragma once
// IPOPT options used by solve(). Defaults are quiet.
#include <map>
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
  /// IPOPT derivative_test: "none", "first-order", "second-order", "only-second-order".
  std::string derivative_test = "none";
  /// Any other IPOPT option by name; the value is parsed according to the option's registered
  /// type (number, integer, string). Applied last, so it overrides the fields above.
  std::map<std::string, std::string> extra_options;
};

}  // namespace contacto::nlp
