#pragma once
/// \file
/// The paper's Sec. II example: a planar arm with two unit links, absolute link angles q1, q2,
/// whose end effector (cos q1 + cos q2, sin q1 + sin q2) must stay on the line x = 1:
///
///     h(t) = cos q1(t) + cos q2(t) - 1 = 0   for every t in [0, T].
///
/// Starting at rest from q1(0) = q1_start (q2(0) = acos(1 - cos q1_start)), the optimizer is asked
/// to raise the end effector: minimize (y(T) - (y(0) + rise))^2 plus a small smoothness term. Three ways of holding h = 0:
///
///  - BothJointsTaylorEquality: q1, q2 cubic B-splines, every Taylor coefficient of h (order K) on
///    every interval set to zero (IPOPT equalities). This states "h = 0 over the interval" but
///    gives N (K + 1) equalities for 2 (N + 3) - 2 free control points: IPOPT refuses the problem
///    (not enough degrees of freedom) as soon as N >= 2.
///  - BothJointsBand: q1, q2 cubic B-splines, -eps <= h <= eps held on every interval through a
///    formulation of the constraints layer (one constraint polynomial per side). With the hull
///    formulation and eps = 0 every Bernstein coefficient of h~ vanishes, i.e. h~ = 0 over each
///    interval: the equality held over the intervals, as inequalities IPOPT accepts. The paper's
///    argument says only constant motions remain. eps = 1e-4 is the paper's practical remedy.
///  - Eliminated: only q1 is a B-spline, q2 = acos(1 - cos q1) (the explicit solution), with the
///    bound -pi/2 <= q1 <= pi/2 held continuously. h = 0 holds by construction.
///
/// Every variant uses the same time grid: N uniform intervals = the spans of clamped uniform cubic
/// B-splines with N + 3 control points, Taylor order K = 5 on each interval (tau = t - t_mid).
#include <Eigen/Core>

#include "contacto/constraints/formulation.hpp"
#include "contacto/nlp/problem.hpp"
#include "contacto/nlp/solver_settings.hpp"
#include "contacto/nlp/solver_status.hpp"

namespace contacto::study {

enum class TwoLinkVariant { BothJointsTaylorEquality, BothJointsBand, Eliminated };

/// "taylor-equality", "band", "eliminated".
const char* toString(TwoLinkVariant variant);

/// IPOPT settings of the study: at most 500 iterations; mu_init = 1e-6 and slack pushes of 1e-8,
/// because the band constraints start at a value eps (1e-4) far below IPOPT's default push of
/// 1e-2 (which would make the constant start look infeasible).
nlp::SolverSettings twoLinkSolverSettings();

struct TwoLinkSettings {
  TwoLinkVariant variant = TwoLinkVariant::BothJointsBand;
  double band = 1e-4;        ///< eps of BothJointsBand (>= 0)
  /// How the band (BothJointsBand) and the bound on q1 (Eliminated) are held on each interval.
  ConstraintFormulation formulation = ConstraintFormulation::Hull;
  int samples = 3;  ///< points per interval for ConstraintFormulation::Sampled
  /// Add the critical-point term to the constraints' Hessian (constraints/formulation.hpp): exact
  /// for continuous-min (and continuous-critical's real critical rows); off: the fixed-tau
  /// Hessian, the default.
  bool critical_point_hessian = false;
  double duration = 1.0;     ///< T, seconds
  int intervals = 5;         ///< N: spans of the splines = constraint intervals (>= 1)
  double q1_start = -0.5;    ///< rad, in (-pi/2, pi/2)
  double rise = 0.3;         ///< requested y(T) - y(0), m
  /// Weight of the smoothness term sum (P_{i+1} - 2 P_i + P_{i-1})^2 added to (y(T) - target)^2:
  /// makes the optimum unique (the smoothest motion); small enough not to matter for the target.
  double smoothing = 1e-2;
  int dense_samples = 4001;  ///< uniform samples of [0, T] for the dense check (>= 2)
  nlp::SolverSettings solver = twoLinkSolverSettings();
};

struct TwoLinkResult {
  nlp::SolverStatus status = nlp::SolverStatus::Error;
  std::string message;          ///< IPOPT's return status name
  int iterations = 0;
  double objective = 0.0;       ///< (y(T) - target)^2 + smoothing term, as IPOPT reports it
  double target_error = 0.0;    ///< |y(T) - target| from the dense evaluation
  double solve_time_s = 0.0;
  int variables = 0;            ///< free (non-fixed) control points
  int equalities = 0;
  int inequalities = 0;
  double y_start = 0.0, y_end = 0.0, y_target = 0.0;
  /// Dense check (independent of the Taylor models: exact trigonometry at dense_samples times):
  double max_excursion = 0.0;   ///< max_t max(|q1(t) - q1(0)|, |q2(t) - q2(0)|), rad
  double max_abs_h = 0.0;       ///< max_t |cos q1 + cos q2 - 1|, m
  double min_q1_margin = 0.0;   ///< min_t (pi/2 - |q1(t)|), rad
  Eigen::VectorXd q1_control, q2_control;  ///< control points (q2 empty for Eliminated)
};

/// Sizes and variable offsets of the problem built by buildTwoLinkProblem.
struct TwoLinkProblemInfo {
  int control_points = 0;       ///< per joint spline
  Eigen::Index q1_offset = 0;   ///< control points of q1 in x
  Eigen::Index q2_offset = -1;  ///< of q2 (-1 for Eliminated)
  int free_variables = 0, equalities = 0, inequalities = 0;
};

/// Assemble (and finalize) the NLP of the variant into an empty `problem` (exposed for tests:
/// derivative checks). Bad settings: InputError.
TwoLinkProblemInfo buildTwoLinkProblem(const TwoLinkSettings& settings, nlp::Problem& problem);

/// Build and solve the variant; the returned point is checked densely. Bad settings: InputError.
TwoLinkResult solveTwoLinkArm(const TwoLinkSettings& settings);

/// y0 + rise for the start posture of `settings` (the target height).
double twoLinkTargetHeight(const TwoLinkSettings& settings);

}  // namespace contacto::study
