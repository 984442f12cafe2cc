#pragma once
// Finite-difference check of a Problem's derivatives, independent of IPOPT.
#include <Eigen/Core>

#include "contacto/nlp/problem.hpp"

namespace contacto::nlp {

/// Largest disagreement between the analytic derivatives and central finite differences.
/// abs = |analytic - fd|; rel = abs / max(1, |fd|). Entries OUTSIDE the declared structure are
/// compared too (the analytic value there is 0), so a missing structural entry is caught.
/// worst_row / worst_col locate the largest absolute error (-1 when the error is 0).
struct DerivativeError {
  double max_abs = 0.0;
  double max_rel = 0.0;
  Eigen::Index worst_row = -1;
  Eigen::Index worst_col = -1;
};

struct DerivativeCheckResult {
  DerivativeError gradient;  ///< d f / dx (row 0)
  DerivativeError jacobian;  ///< d g / dx
  DerivativeError hessian;   ///< lower triangle of d^2 (objective_factor f + lambda^T g) / dx^2
  bool hessian_checked = false;  ///< false when some component provides no Hessian
  double maxAbs() const;
  double maxRel() const;
};

/// Compare gradient, Jacobian and (if available) Hessian of the Lagrangian at x with central
/// differences of step `step` (objective/constraints for first derivatives; the analytic gradient
/// and Jacobian for the Hessian). Costs O(n) dense evaluations: meant for tests and debugging.
/// The problem is finalized if needed and left at iterate x. Bad sizes: LogicError.
DerivativeCheckResult checkDerivatives(Problem& problem, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                                       double objective_factor = 1.0, double step = 1e-6);

}  // namespace contacto::nlp
