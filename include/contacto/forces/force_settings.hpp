#pragma once
/// \file
/// Settings of the contact-force optimization (paper Sec. V): force splines, intervals, Taylor
/// order, constraint formulation, friction model, cost regularization.
#include <string>
#include <vector>

#include "contacto/constraints/formulation.hpp"
#include "contacto/contact/friction.hpp"

namespace contacto {

/// Taylor orders K the force problem supports: the setup expands on Jet<K> with K fixed at
/// compile time (ForceProblemSetup dispatches over this range), and every per-order buffer is
/// sized for kMaxTaylorOrder + 1 coefficients.
inline constexpr int kMinTaylorOrder = 3;
inline constexpr int kMaxTaylorOrder = 7;

/// How the continuous formulations are handed to IPOPT (docs/forces.md, "Exchange").
enum class ContinuousStrategy {
  /// Semi-infinite exchange: each IPOPT solve has rows at FIXED tau (smooth in x); after each
  /// solve the analytic minimum of every Taylor model (eq. 15) is computed and, where it is below
  /// -exchange_tolerance, its minimizer (continuous-min) or every violated local minimum
  /// (continuous-critical) joins the interval's points; stops when none is violated.
  Exchange,
  /// The paper's rows as such: g~(tau*(x)) with tau* recomputed at every iterate (eq. 17). Fast
  /// when few constraints are active; nonsmooth when tau* jumps between two local minima.
  Direct
};

/// "exchange", "direct".
std::string toString(ContinuousStrategy strategy);
/// Inverse of toString; InputError naming the accepted values otherwise.
ContinuousStrategy parseStrategy(const std::string& name);

/// Discretization and cost of the force problem.
struct ForceProblemSettings {
  int force_degree = 3;              ///< degree of the f~ B-splines (cubic in the paper), 1..15
  int force_control_points = 20;     ///< per component of f~ (clamped uniform knots), >= degree + 1
  double max_interval_length = 0.2;  ///< [s]; intervals follow all spline knots, subdivided to <= this
  int taylor_order = 5;              ///< K, kMinTaylorOrder..kMaxTaylorOrder
  ConstraintFormulation formulation = ConstraintFormulation::ContinuousMin;
  int samples_per_interval = 1;      ///< Sampled: uniform points per interval, both ends included (1: the midpoint)
  FrictionModel friction = FrictionModel::ExactCone;
  /// Weight of the smoothing term regularization * integral |d^2 f~/dt^2|^2 dt [N^2 s^-3] added to
  /// integral |f|^2 dt (0: the pure integral of |f|^2, the paper's cost).
  double regularization = 0.0;
  /// Add the envelope term -a a^T / g~''(tau*) to the Hessian rows at a moving interior critical
  /// point (the exact Hessian of g~(x, tau*(x))). Off by default: the Hessian is then
  /// sum_m w_m d^2 g_m / dx^2 at fixed tau (the constraints layer's convention), which IPOPT
  /// handles better near flat minima where 1 / g~'' blows up (docs/forces.md).
  bool envelope_hessian = false;
  /// Continuous formulations only: exchange loop (default) or the direct rows (see the enum).
  ContinuousStrategy strategy = ContinuousStrategy::Exchange;
  /// Exchange: a point joins an interval where the Taylor model's cone margin mu u_n - |u_t| (or
  /// normal force, or pyramid face) is below -exchange_tolerance [N].
  double exchange_tolerance = 1e-4;
  /// Exchange: start each round from the previous primal-dual point (IPOPT warm start).
  bool exchange_warm_start = true;
  /// Exchange: at most this many rounds (then status IterationLimit).
  int max_exchange_rounds = 40;
  /// Exchange: what solves a round. Every round is a strictly convex QP (linear rows, the cost's
  /// constant positive definite Hessian), so by default the dual active-set method
  /// (nlp::DualActiveSetQp), each round continuing from the previous one's optimum and active
  /// set; Ipopt: nlp::solve per round (the earlier path, kept as a second method).
  bool exchange_by_ipopt = false;
  /// Sampled and hull: what solves their fixed rows. Default (false): the dual active-set QP on
  /// the linear rows, the exact cone's quadratic rows checked at its optimum, and, only where a
  /// cone row is violated there, IPOPT on the direct rows as with true
  /// (fixed_row_solve.hpp; ForceOptimizationResult::solve_path says which). True: IPOPT on the
  /// direct rows from the unconstrained minimizer (the earlier path, kept as a second method).
  bool fixed_rows_by_ipopt = false;
  /// Safety margin delta [N]: the constraints ask mu f_n - |f_t| >= delta (and f_n >= delta / mu)
  /// instead of >= 0, by shifting u_n by delta / mu in every constraint function. It absorbs
  /// the Taylor model's error (order h^(K+1)) and IPOPT's feasibility tolerance, so that the
  /// EXACT dense margin stays >= 0. 0 reproduces the paper's constraints.
  double constraint_margin = 1e-3;
  /// Fixed interval boundaries t_0 = motion start < ... < t_N = motion end (every knot of q and f~
  /// must be one); empty: automatic (all knots, subdivided to max_interval_length).
  std::vector<double> interval_boundaries;
};

/// Throws InputError naming the field ("settings.<field>") and what is expected.
void validate(const ForceProblemSettings& settings);

}  // namespace contacto
