#pragma once
// A joint trajectory q(t), t in [0, T], as one clamped B-spline of dimension nq (degree 5 by
// default: accelerations and jerk continuous), with the support foot fixed in the world as the
// kinematic root. Constraint intervals of the force optimization follow the spline's knots
// (BSpline::breakpoints()), so that q is one polynomial on every interval.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto {

/// Options of the least-squares joint B-spline fit (BSpline::fit on dense samples).
struct JointSplineOptions {
  int degree = 5;
  /// Number of control points; 0 = automatic: one uniform knot span per `span_duration` seconds.
  int control_points = 0;
  double span_duration = 0.2;  ///< used when control_points == 0 (the paper's interval length)
  double smoothing = 0.0;      ///< jerk-integral smoothing weight of BSpline::fit (0: plain least squares)
};

/// The joint motion: names of the coordinates (Model::jointNames()), their B-spline, and the fixed root.
struct JointMotion {
  std::vector<std::string> joint_names;
  BSpline trajectory;                                      ///< dimension nq, on [0, duration]
  std::string root_link;                                   ///< the support link fixed in the world
  Eigen::Isometry3d root_pose = Eigen::Isometry3d::Identity();  ///< its world pose

  double duration() const { return trajectory.t1(); }
  Eigen::VectorXd position(double t) const { return trajectory.evaluate(t, 0); }
  Eigen::VectorXd velocity(double t) const { return trajectory.evaluate(t, 1); }
  Eigen::VectorXd acceleration(double t) const { return trajectory.evaluate(t, 2); }
  /// The FixedRoot of this motion on `model` (InputError if the model lacks the root link).
  FixedRoot fixedRoot(const Model& model) const { return FixedRoot(model, root_link, root_pose); }
};

/// Fits columns `samples` (nq x N) at `times` (increasing, N entries) by a clamped uniform B-spline
/// on [times.front(), times.back()]. InputError when there are too few samples for the requested
/// control points or the fit is ill-posed (message says which).
BSpline fitJointSpline(const std::vector<double>& times, const Eigen::MatrixXd& samples,
                       const JointSplineOptions& options = {});

/// World pose of `link` when the URDF root link is at `urdf_root_pose` and the joints at q:
/// used to place the fixed root (the support sole) from a floating-base pose such as half-sitting's.
Eigen::Isometry3d linkPoseFromUrdfRoot(const Model& model, const std::string& link, const Eigen::VectorXd& q,
                                       const Eigen::Isometry3d& urdf_root_pose);

}  // namespace contacto
