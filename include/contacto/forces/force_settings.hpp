#pragma once
/// \file
/// Settings of the contact-force optimization (paper Sec. V): force splines, intervals, Taylor
/// order, constraint formulation, friction model, cost regularization.
#include <string>

namespace contacto {

/// How "g(x, t) >= 0 for every t of an interval" becomes finitely many constraints (Sec. IV).
enum class ConstraintFormulation {
  ContinuousMin,       ///< g~(tau_min(x)) >= 0, one row per function and interval (eqs. 15, 17)
  ContinuousCritical,  ///< g~ >= 0 at both ends and at every critical point (K + 1 rows, fixed)
  Sampled,             ///< g~ >= 0 at samples_per_interval fixed times (refs. [3], [8])
  Hull                 ///< every Bernstein coefficient of g~ on the interval >= 0 (ref. [2])
};

/// Friction model of one contact point.
enum class FrictionModel {
  ExactCone,  ///< f_n >= 0 and mu^2 f_n^2 - |f_t|^2 >= 0
  Pyramid     ///< the 4-face pyramid INSCRIBED in the cone (mu / sqrt 2): conservative
};

/// "continuous-min", "continuous-critical", "sampled", "hull".
std::string toString(ConstraintFormulation formulation);
/// Inverse of toString; InputError naming the accepted values otherwise.
ConstraintFormulation parseFormulation(const std::string& name);
/// "exact-cone", "pyramid".
std::string toString(FrictionModel model);
/// Inverse of toString; InputError naming the accepted values otherwise.
FrictionModel parseFrictionModel(const std::string& name);

/// Discretization and cost of the force problem.
struct ForceProblemSettings {
  int force_degree = 3;              ///< degree of the f~ B-splines (cubic in the paper), 1..15
  int force_control_points = 20;     ///< per component of f~ (clamped uniform knots), >= degree + 1
  double max_interval_length = 0.2;  ///< [s]; intervals follow all spline knots, subdivided to <= this
  int taylor_order = 5;              ///< K (supported: 3..7, compile-time dispatch)
  ConstraintFormulation formulation = ConstraintFormulation::ContinuousMin;
  int samples_per_interval = 1;      ///< Sampled: midpoints of this many equal sub-pieces per interval
  FrictionModel friction = FrictionModel::ExactCone;
  /// Weight of the smoothing term regularization * integral |d^2 f~/dt^2|^2 dt [N^2 s^-3] added to
  /// integral |f|^2 dt (0: the pure integral of |f|^2, the paper's cost).
  double regularization = 0.0;
  /// Add the envelope term -a a^T / g~''(tau*) to the Hessian rows at a moving interior critical
  /// point (the exact Hessian of g~(x, tau*(x))). Off by default: the Hessian is then
  /// sum_m w_m d^2 g_m / dx^2 at fixed tau (the constraints layer's convention), which IPOPT
  /// handles better near flat minima where 1 / g~'' blows up (docs/forces.md).
  bool envelope_hessian = false;
};

/// Throws InputError naming the field ("settings.<field>") and what is expected.
void validate(const ForceProblemSettings& settings);

}  // namespace contacto
