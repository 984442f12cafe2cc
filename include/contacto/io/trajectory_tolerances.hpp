#pragma once
/// \file
/// The tolerances with which an optimized motion is judged: by the solve's own dense check and
/// its report (io/trajectory_run.hpp, io/trajectory_figures.hpp) and by `contacto check`
/// (io/check_trajectory.hpp). One object, so that the two verdicts cannot drift apart.

namespace contacto::io {

/// Tolerances of the trajectory comparisons (stated in docs/scenarios.md, "contacto check").
struct TrajectoryCheckTolerances {
  double torque_relative = 1e-9;  ///< torques.csv vs inverse dynamics: <= this * weight * 1 m [N m]
  double ratio = 1e-9;            ///< report.json ratios vs recomputation (absolute)
  double length = 1e-10;          ///< [m] drift, CoM, joint-limit excursion vs recomputation
  double ratio_limit = 1.0 + 1e-6;  ///< velocity and torque ratios must stay <= this
  /// [rad or m] allowed excursion beyond a joint limit: the exact limit families are held by the
  /// exchange to its tolerance (TrajectorySettings::exchange_tolerance, 1e-6), plus rounding.
  double joint_limit = 1e-6 + 1e-8;
  double drift_relative = 1e-3;   ///< drift <= contact_drift * (1 + this)
  double com_relaxation = 1e-7;   ///< [m] CoM error <= com_tolerance + this (IPOPT's bound relaxation)
  double goal_relaxation = 1e-7;  ///< [m or rad] pose-goal errors <= tolerance + this (the same relaxation)
};

}  // namespace contacto::io
