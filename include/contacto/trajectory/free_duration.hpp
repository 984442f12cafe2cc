#pragma once
/// \file
/// The duration T as a variable of the trajectory problem (TRAJECTORY.md, "Duration as a
/// variable"; the paper: "the t_i are expressed as fixed fractions of T"). Everything is expanded in
/// normalized time, so T enters algebraically (duration.hpp, interval_derivatives.hpp):
///   friction, torque rows   through d_f and tau, inertial terms homogeneous of degree -2 in T
///                           (IntervalForces::local_T, IntervalDerivatives::torque_T);
///   velocity rows           (1 - m) -+ Q_s / (v_max T): d/dT = ((1 - m) - row) / T;
///   integrals               dt = T ds: int |f|^2, int |tau|^2 gain the factor T; int |q'''|^2 = T^-5 (...);
///   drift, joint positions, rest, CoM goal: functions of Q(s) only, no T.
/// The Hessian in T of a spline quadratic cost c = w T^e q(P), q a sum of squares of residuals r(P):
/// the Gauss–Newton cross term of the residual T^(e/2) r, d2c/dPdT ~ (e / 2T) dc/dP (the exact one,
/// (e / T) dc/dP, makes the matrix indefinite for e = -5; on the constraints' tangent space at a
/// solution dc/dP . dP = 0, so the cross term does not change the reduced Hessian there), and
/// d2c/dT2 = e (e - 1) c / T^2 exact where that is positive semidefinite (forEachDurationEntry).
#include <algorithm>
#include <memory>

#include <Eigen/Core>

#include "contacto/nlp/cost_term.hpp"
#include "contacto/trajectory/spline_costs.hpp"

namespace contacto {

struct TrajectorySettings;
class TrajectoryEvaluation;

/// InputError unless the duration settings are consistent: fixed (weight_duration must be 0), or
/// free with 0 < duration_min <= duration <= duration_max < inf, duration_min < duration_max; a
/// free duration excludes pose goals (their times are real times).
void validateFreeDuration(const TrajectorySettings& settings);

/// w_T T (settings.weight_duration), linear: no curvature.
std::unique_ptr<nlp::CostTerm> makeDurationCost(TrajectoryEvaluation& evaluation);

/// The T row of the Hessian of weight * cost(P, T) (see above): visit(row, col, value)
/// for (T, free joint columns) and (T, T), lower triangle, T the last variable. `scratch` holds
/// dc/dP (nq x control points). With weight 0 only the structure is meaningful.
template <class Visit>
void forEachDurationEntry(const TrajectoryEvaluation& e, const SplineQuadraticCost& cost, double weight,
                          Eigen::MatrixXd& scratch, Visit&& visit);

}  // namespace contacto

#include "contacto/trajectory/trajectory_problem.hpp"

namespace contacto {

template <class Visit>
void forEachDurationEntry(const TrajectoryEvaluation& e, const SplineQuadraticCost& cost, double weight,
                          Eigen::MatrixXd& scratch, Visit&& visit) {
  const TrajectorySetup& s = e.setup();
  const double T = e.duration();
  const Eigen::MatrixXd& P = e.jointSpline().controlPoints();
  double dT = 0.0;
  cost.gradient(P, T, scratch, dT);
  const double cross = 0.5 * cost.exponent() / T;
  const Eigen::Index t = e.tColumn();
  for (int cp = TrajectorySetup::kFixedFront; cp < s.joint_control_points; ++cp)
    for (int c = 0; c < s.nq; ++c)
      visit(t, e.qOffset() + static_cast<Eigen::Index>(cp - TrajectorySetup::kFixedFront) * s.nq + c,
            weight * cross * scratch(c, cp));
  // d2c/dT2: the exact e (e - 1) c / T^2 where that keeps the matrix positive semidefinite (e <= 0:
  // the Schur complement of the P-P block is (e^2 / 2 - e) c / T^2 >= 0), else Gauss–Newton's e^2 c / (2 T^2).
  // Measured on the jerk (e = -5): Gauss–Newton's 12.5 instead of 30 made IPOPT converge linearly in T.
  const double ex = cost.exponent();
  visit(t, t, weight * std::max(ex * (ex - 1.0), 0.5 * ex * ex) * cost.value(P, T) / (T * T));
}

}  // namespace contacto
