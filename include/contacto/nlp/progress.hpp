#pragma once
// Per-iteration progress reported by the solver.
#include <functional>

namespace contacto::nlp {

/// What IPOPT reports at the end of each iteration (its intermediate_callback), iteration 0 being
/// the initial point.
struct IterationInfo {
  int iteration = 0;
  double objective = 0.0;
  double inf_pr = 0.0;      ///< primal infeasibility (max constraint violation, scaled)
  double inf_du = 0.0;      ///< dual infeasibility
  double mu = 0.0;          ///< barrier parameter
  double d_norm = 0.0;      ///< step size (infinity norm)
  double regularization = 0.0;
  double alpha_du = 0.0;
  double alpha_pr = 0.0;
  int ls_trials = 0;        ///< line-search trials
  bool restoration = false; ///< in the restoration phase
  /// Set by callers that chain several solves (the forces layer's exchange strategy): 1-based
  /// round and its constraint count; 0 for a single solve.
  int round = 0;
  long constraints = 0;
};

/// Called once per iteration; return false to stop the solve (status UserStop).
using ProgressCallback = std::function<bool(const IterationInfo&)>;

}  // namespace contacto::nlp
