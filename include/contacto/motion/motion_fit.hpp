#pragma once
// Fitting sampled joint motions (CSV files) by the joint B-spline so that the spline REPRODUCES
// the samples: the fit error (max over samples of |q_fit - q_data| per joint, and of the URDF root
// link's position / orientation error through forward kinematics from the fixed root) is measured,
// and the knots are refined automatically (every span holding a sample out of tolerance is halved)
// until the error is below the tolerance (default 1e-4 rad / 1e-4 m, the paper's epsilon).
//
// Derivatives: a least-squares spline can match the positions and still start with an
// acceleration the data does not have (end spans see samples on one side only; issue 10 measured
// 19 m/s^2 on a motion starting from rest). Where the samples determine the acceleration (second
// differences of step h and 2h agree), the fit's q'' is compared with them, and spans where it
// differs by more than `acceleration_tolerance` of the motion's largest acceleration are refined too.
//
// Bounded work: refinement stops with an InputError naming the worst joint and time when the
// control points would exceed `max_control_points` or a span to split holds too few samples.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/motion/joint_motion.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto {

/// What "reproduced" means for a fitted motion.
struct MotionFitTolerance {
  double joint_rad = 1e-4;      ///< max |q_fit - q_data| of every joint [rad or m]
  double base_m = 1e-4;         ///< max position error of the URDF root link [m]
  double base_rad = 1e-4;       ///< max orientation error of the URDF root link [rad]
  /// Max |q''_fit - q''_data| as a fraction of max |q''_data| (over samples where the data
  /// determines q''); <= 0 disables the acceleration check.
  double acceleration_tolerance = 0.02;
  int max_control_points = 2000;  ///< refinement cap (bounded work)
  bool refine = true;             ///< false: fit once on the given knots and only measure
};

/// Fit error of a spline against samples (worst case over the samples).
struct MotionFitError {
  double max_joint_rad = 0.0;  ///< max over samples and joints of |q_fit - q_data|
  std::string joint;           ///< the joint where it occurs
  double t_joint = 0.0;        ///< and when [s]
  double max_base_m = 0.0;     ///< max position error of the URDF root link [m]
  double t_base_m = 0.0;
  double max_base_rad = 0.0;   ///< max orientation error of the URDF root link [rad]
  double t_base_rad = 0.0;
  /// Acceleration check: max |q''_fit - q''_data| [rad/s^2] where the data determines q'', the
  /// joint and time, the reference max |q''_data|, and how many samples were checked.
  double max_acceleration_error = 0.0;
  std::string acceleration_joint;
  double t_acceleration = 0.0;
  double max_data_acceleration = 0.0;
  int acceleration_samples = 0;
};

/// Result of fitMotionSamples.
struct MotionFit {
  BSpline spline;
  MotionFitError error;          ///< of `spline`
  MotionFitError initial_error;  ///< of the first fit, on the requested knots
  int initial_control_points = 0;
  int refinements = 0;           ///< refinement rounds (0: the requested knots were enough)
  bool within_tolerance(const MotionFitTolerance& tol) const;
};

/// Measures `spline` against samples q (nq x N) at `times`; the base error uses forward
/// kinematics from `root` (the motion's fixed root). Joint names for the message: model's.
MotionFitError motionFitError(const Model& model, const FixedRoot& root, const std::vector<double>& times,
                              const Eigen::MatrixXd& samples, const BSpline& spline);

/// Fits the samples (fitJointSpline's knots first), then refines until `tolerance` holds.
/// InputError (bounded work, naming joint and time) when it cannot; `source` prefixes messages,
/// whose times are times + time_offset (the file's clock).
MotionFit fitMotionSamples(const Model& model, const FixedRoot& root, const std::vector<double>& times,
                           const Eigen::MatrixXd& samples, const JointSplineOptions& options,
                           const MotionFitTolerance& tolerance, const std::string& source, double time_offset = 0.0);

}  // namespace contacto
