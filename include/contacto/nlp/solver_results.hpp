#pragma once
// What solve() returns.
#include <limits>
#include <string>

#include <Eigen/Core>

#include "contacto/nlp/solver_status.hpp"

namespace contacto::nlp {

struct SolverResults {
  SolverStatus status = SolverStatus::Error;
  std::string message;        ///< IPOPT's return status name (e.g. "Solve_Succeeded")
  int iterations = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd x;          ///< final primal point (size n)
  Eigen::VectorXd g;          ///< g(x) (size m)
  Eigen::VectorXd z_lower;    ///< multipliers of x >= x_l (size n)
  Eigen::VectorXd z_upper;    ///< multipliers of x <= x_u (size n)
  Eigen::VectorXd lambda;     ///< constraint multipliers (size m)
  double solve_time_s = 0.0;  ///< wall time of IPOPT's optimize call
  /// max over variable and constraint bounds of the violation at x (unscaled, >= 0)
  double max_constraint_violation = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace contacto::nlp
