#pragma once
/// \file
/// Exact evaluation (no Taylor series) of a trajectory solution and its dense check, the
/// trajectory-specific part of report.json's check (issue 12): joint position limits, velocity
/// limits, torque limits, drift of the non-root contact surfaces. Friction, unilaterality and the
/// Newton–Euler residual of the same solution are the forces layer's dense check applied to the
/// real-time splines (`realTimeSpline`).
///
/// A solution is a joint spline Q(s) and a force spline f~(s) in normalized time s = t / T with the
/// duration T: q(t) = Q(t / T), q' = Q_s / T, q'' = Q_ss / T^2.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contacto/contact/contact_set.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/spline/bspline.hpp"
#include "contacto/trajectory/interval_forces.hpp"

namespace contacto {

/// The real-time spline of a normalized-time one: the same control points on knots scaled by T.
BSpline realTimeSpline(const BSpline& normalized, double duration);

/// One instant of a trajectory solution, evaluated exactly.
struct TrajectorySample {
  double t = 0.0;                   ///< real time
  Eigen::VectorXd q, qd, qdd, tau;  ///< nq each (tau: URDF convention, contact forces applied)
  Eigen::Matrix3Xd forces;          ///< world forces, parametrization order (TrajectoryContacts)
  Eigen::Matrix3Xd points;          ///< world positions of the contact points
};

/// Evaluates q, q', q'', the contact forces f = Y d_f + Z(q) f~ and the joint torques at real time
/// t in [0, T] (NumericError outside, or for a non-finite result).
TrajectorySample evaluateTrajectory(const Model& model, const FixedRoot& root, const TrajectoryContacts& contacts,
                                    const BSpline& q, const BSpline& ftilde, double duration, double t);

/// Which limits to check and their scale (the scenario's limit scale: limit = scale * URDF limit).
struct TrajectoryLimitSettings {
  bool positions = true, velocities = true, torques = true;
  double velocity_scale = 1.0, torque_scale = 1.0;
};

struct TrajectoryCheck {
  int samples = 0;
  /// max over joints and time of max(q_min - q, q - q_max, 0) [rad or m]: exact (every polynomial
  /// piece's extrema), not sampled.
  double max_joint_limit_violation = 0.0;
  /// min over joints and time of the distance to the nearest limit (negative when violated).
  double min_joint_limit_margin = 0.0;
  std::string joint_limit_joint;  ///< the joint of the largest excursion / closest approach
  /// max |q'| / (scale * v_max): exact per polynomial piece as well.
  double max_velocity_limit_ratio = 0.0;
  std::string velocity_joint;
  /// max |tau| / (scale * tau_max) over the samples.
  double max_torque_limit_ratio = 0.0;
  std::string torque_joint;
  double torque_time = 0.0;
  /// max over non-root surfaces (three points each), axes and samples of |p(t) - p(0)| [m].
  double max_contact_drift_m = 0.0;
  std::string drift_surface;
};

/// Dense check at `times` (real time; e.g. 1 kHz plus the interval boundaries). Joint position and
/// velocity limits are checked exactly on every knot span (polynomial extrema), the torques and the
/// drift at the times. Joints with infinite limits are skipped. The three checked points of a
/// surface are those of its points spanning the largest triangle.
TrajectoryCheck checkTrajectory(const Model& model, const FixedRoot& root, const ContactSet& contact_set,
                                const TrajectoryContacts& contacts, const BSpline& q, const BSpline& ftilde,
                                double duration, const std::vector<double>& times,
                                const TrajectoryLimitSettings& limits = {});

/// Indices (within the surface) of the three points spanning the largest triangle (the points a
/// drift constraint holds). Needs >= 3 points (InputError otherwise, or if they are collinear).
std::vector<int> driftCheckPoints(const ContactSurface& surface);

}  // namespace contacto
