#pragma once
// A small solver for "hard tasks exactly, soft tasks as well as possible, inside box bounds":
//
//     minimize  1/2 |r_s(x)|^2   subject to  r_h(x) = 0,  lower <= x <= upper.
//
// Each iteration linearizes both residuals and takes the step
//   dx = dx_h + Z y,
//   dx_h = -J_h^T (J_h J_h^T + mu I)^{-1} r_h        (Levenberg–Marquardt / damped least squares,
//                                                    mu = damping |r_h|^2 + min_damping, so it is
//                                                    Gauss–Newton near a solution and damped far
//                                                    from one or near a singularity),
//   Z = basis of the null space of J_h (QR of J_h^T),
//   y = argmin |J_s (dx_h + Z y) + r_s|^2            (soft tasks only move inside that null space).
// Variables sitting at a bound and pushed outwards are frozen (an active set recomputed every
// iteration); while |r_h| > soft_activation only the hard step is taken; the step is capped and backtracked on the exact-penalty merit rho |r_h| + 1/2 |r_s|^2.
// The hard tasks are therefore met to `hard_tolerance` (not traded against the soft ones), and
// a target that cannot be met ends at a stationary point of |r_h| with status Infeasible.
#include <functional>
#include <string>

#include <Eigen/Core>

namespace contacto {

/// Outcome of an IK / constrained least-squares solve. Only `Converged` means the hard tasks hold.
enum class IkStatus {
  Converged,         ///< hard residual <= hard_tolerance and the step has vanished
  Infeasible,        ///< the hard residual stalled at a stationary point (target unreachable)
  MaxIterations,     ///< iteration limit reached before convergence
  NumericalFailure,  ///< non-finite residuals or Jacobians
};

/// Human-readable status name ("converged", "infeasible", ...).
const char* toString(IkStatus status);

/// Solver settings (defaults suit joint angles in rad and task errors in m / rad).
struct IkSettings {
  int max_iterations = 200;
  double hard_tolerance = 1e-10;    ///< max |r_h| entry at convergence (weighted units)
  double step_tolerance = 1e-8;     ///< max |dx| entry at convergence
  double damping = 1.0;             ///< LM damping mu = damping |r_h|^2 + min_damping
  double min_damping = 1e-12;
  double max_step = 0.3;            ///< cap on max |dx| entry per iteration
  double soft_activation = 1e-2;    ///< soft tasks act once |r_h| <= this (pure LM on r_h before)
  double stationarity_tolerance = 1e-7;  ///< |J_h^T r_h| / |r_h| below this with |r_h| large: infeasible
};

/// The problem: sizes, bounds and a callback filling residuals and Jacobians at x.
struct LeastSquaresProblem {
  Eigen::Index variables = 0;
  Eigen::Index hard_rows = 0;
  Eigen::Index soft_rows = 0;
  Eigen::VectorXd lower, upper;  ///< box bounds (size `variables`; +-inf for none)
  /// Fills r_h (hard_rows), J_h (hard_rows x variables), r_s (soft_rows), J_s (soft_rows x variables).
  std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& r_hard, Eigen::MatrixXd& J_hard,
                     Eigen::VectorXd& r_soft, Eigen::MatrixXd& J_soft)>
      evaluate;
};

/// Result of a solve.
struct LeastSquaresResult {
  IkStatus status = IkStatus::MaxIterations;
  Eigen::VectorXd x;
  int iterations = 0;
  double hard_residual = 0.0;  ///< max |r_h| entry at x
  double soft_cost = 0.0;      ///< 1/2 |r_s|^2 at x
  [[nodiscard]] bool converged() const { return status == IkStatus::Converged; }
};

/// Solves the problem from x0 (clamped into the bounds first). Throws NumericError on inconsistent
/// sizes or lower > upper.
LeastSquaresResult solveConstrainedLeastSquares(const LeastSquaresProblem& problem, const Eigen::VectorXd& x0,
                                                const IkSettings& settings = {});

}  // namespace contacto
