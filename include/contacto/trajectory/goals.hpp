#pragma once
/// \file
/// Pointwise goals of a trajectory (TRAJECTORY.md, constraint table: "CoM(T) = CoM(0) + offset, a
/// hand pose at a time, within a tolerance") with their exact Jacobians with respect to the joint
/// control points. The joint spline is in normalized time s in [0, 1], so a goal "at a time" is at
/// a fraction s of the duration and does not depend on T.
///
/// Jacobian layout: columns i * nq + c for the control points i listed in `control_points` (in
/// order), i.e. block b of nq columns belongs to control point control_points[b].
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto {

struct GoalValue {
  Eigen::VectorXd value;
  Eigen::MatrixXd jacobian;        ///< value.size() x (control_points.size() * nq)
  std::vector<int> control_points;  ///< the control points the goal depends on
};

/// CoM(Q(s_end)) - CoM(Q(s_start)) - offset (3). Usually s_start = 0, s_end = 1 (then, on a clamped
/// spline, it depends on P_0 and P_{n-1} only).
GoalValue centerOfMassOffsetGoal(const Model& model, const FixedRoot& root, const BSpline& q,
                                 const Eigen::Vector3d& offset, double s_start = 0.0, double s_end = 1.0);

/// Pose error of a link frame at normalized time s: [p - p_target; log(R R_target^T)] (6), p the
/// world position of `point_in_link` and R the link's world rotation. The orientation rows use the
/// exact derivative of the SO(3) logarithm (inverse left Jacobian), not the small-error approximation.
GoalValue framePoseGoal(const Model& model, const FixedRoot& root, const BSpline& q, std::size_t link,
                        const Eigen::Vector3d& point_in_link, double s, const Eigen::Isometry3d& target);

/// Inverse of the left Jacobian of SO(3) at the rotation vector phi: d log(exp([w] dt) E) / dt =
/// J_l^{-1}(log E) w. Series near phi = 0; |phi| must stay below pi (NumericError otherwise).
Eigen::Matrix3d inverseLeftJacobianSO3(const Eigen::Vector3d& phi);

}  // namespace contacto
