#pragma once
/// \file
/// Tracking terms of the trajectory problem (issue 12, TRAJECTORY.md "Cost" and "goals"):
///
///   reference cost   w_ref int_0^T |q(t) - q_ref(t)|^2 dt, exact (Gram matrices,
///                    SplineQuadraticCost::reference): "repair" a motion that is infeasible as
///                    imposed by finding the nearest feasible one;
///   pose goals       a link point's position (and optionally the link's orientation) at a fraction
///                    s of the duration, within a tolerance per axis: |p(Q(s)) - p*|_inf <= tol_p,
///                    |log(R(Q(s)) R*^T)|_inf <= tol_R (framePoseGoal: exact SO(3)-log derivative).
///
/// Both are components of the composable NLP (nlp::CostTerm, nlp::ConstraintSet) that take their
/// columns from the trajectory evaluation (C_q); trajectory_problem.cpp registers them with
/// addTrackingComponents. Hessians: the reference cost's is exact and constant (2 w T G_0 per
/// joint); the pose rows' curvature is neglected under the Gauss–Newton strategy, as every other
/// constraint's.
#include <string>
#include <vector>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto {

namespace nlp {
class Problem;
}
class TrajectoryEvaluation;
struct TrajectorySetup;

/// A link point's pose at a fraction of the motion.
struct PoseGoal {
  std::string link;                                  ///< a link of the model
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< in the link frame [m]
  double s = 1.0;                                    ///< normalized time in [0, 1] (t = s T)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world target of the point [m]
  std::optional<Eigen::Quaterniond> orientation;      ///< world target of the link frame (none: free)
  double position_tolerance = 1e-3;                   ///< [m] per axis
  double orientation_tolerance = 1e-2;                ///< [rad] per rotation-vector component
};

struct TrackingSettings {
  double weight_reference = 0.0;  ///< w_ref [1 / (rad^2 s)]
  /// q_ref(s) in normalized time on [0, 1] (nq); empty with weight_reference > 0: q0 held still.
  std::optional<BSpline> reference;
  std::vector<PoseGoal> poses;
};

/// Checks the settings against the model (unknown link, reference of the wrong dimension or time
/// range, s outside [0, 1], a non-finite target): InputError naming the goal or the reference.
void validateTracking(const TrajectorySetup& setup);

/// The reference spline the cost uses (the settings' or q0 held still on [0, 1]).
BSpline trackingReference(const TrajectorySetup& setup);

/// Adds the reference cost (when weight_reference > 0) and the pose-goal rows (when any) to a
/// round's problem. The components read the joint spline from `evaluation`.
void addTrackingComponents(nlp::Problem& problem, TrajectoryEvaluation& evaluation);

/// Max-norm errors of a pose goal on a joint spline in normalized time (exact forward kinematics):
/// position max_axis |p - p*| [m], orientation max_component |log(R R*^T)| [rad] (0 without a target).
struct PoseGoalError {
  double position = 0.0, orientation = 0.0;
};
PoseGoalError poseGoalErrorAt(const Model& model, const FixedRoot& root, const BSpline& q, const PoseGoal& goal);

/// The pose error of goal g at the current joint spline of `evaluation`: [p - p*; log(R R*^T)]
/// (3 or 6 values), as the rows hold it.
Eigen::VectorXd poseGoalError(const TrajectoryEvaluation& evaluation, const PoseGoal& goal);

}  // namespace contacto
