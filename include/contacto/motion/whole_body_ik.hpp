#pragma once
// Whole-body inverse kinematics on a fixed-root model (the support foot is the root, so its pose
// is exact by construction): hard tasks (other contact bodies' 6D poses, CoM, a wrist orientation)
// are met to the solver tolerance, soft tasks (posture regularization) are minimized in their null
// space, joint limits are box bounds. Method: Levenberg–Marquardt with a null-space soft step and
// an active set on the bounds (constrained_least_squares.hpp, docs/motion.md).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contacto/model/data.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/motion/constrained_least_squares.hpp"
#include "contacto/motion/ik_task.hpp"

namespace contacto {

/// Error of one task at the solution (unweighted, world frame).
struct IkTaskResidual {
  std::string label;
  double position_error = 0.0;     ///< |p - p_target| over the constrained axes [m] (Pose/Position/CoM)
  double orientation_error = 0.0;  ///< angle of R R_target^T [rad] (Pose/Orientation)
  double posture_error = 0.0;      ///< |q - q_ref| [rad] (Posture)
};

/// Result of a whole-body IK solve. `q` is the last iterate: meaningful as a posture only when
/// status == Converged; otherwise it is the best effort and `tasks` says how far it is.
struct IkResult {
  IkStatus status = IkStatus::MaxIterations;
  Eigen::VectorXd q;
  int iterations = 0;
  std::vector<IkTaskResidual> tasks;  ///< one per task, in the order given
  double max_position_error = 0.0;     ///< over hard tasks [m]
  double max_orientation_error = 0.0;  ///< over hard tasks [rad]
  [[nodiscard]] bool converged() const { return status == IkStatus::Converged; }
};

/// Whole-body IK solver bound to a model and a fixed root (both must outlive it). Holds its
/// workspace (Data and Jacobian buffers) so repeated solves (keyframes) reuse it.
class WholeBodyIk {
 public:
  WholeBodyIk(const Model& model, const FixedRoot& root);

  /// Solves the tasks from q0. Bounds: the model's joint limits. Throws InputError for a task
  /// referring to an unknown link or a posture of the wrong size.
  IkResult solve(const std::vector<IkTask>& tasks, const Eigen::VectorXd& q0, const IkSettings& settings = {});

  /// Residuals of the tasks at q (same definitions as inside the solver).
  std::vector<IkTaskResidual> residuals(const std::vector<IkTask>& tasks, const Eigen::VectorXd& q);

  /// Keeps the solution at least `margin` inside every finite joint limit (0 by default). Motion
  /// generation uses a small margin so that the spline fitted through keyframes that touch a
  /// limit does not overshoot it.
  void setJointLimitMargin(double margin);
  double jointLimitMargin() const { return margin_; }

  const Model& model() const { return model_; }
  const FixedRoot& root() const { return root_; }

 private:
  const Model& model_;
  const FixedRoot& root_;
  Data<double> data_;
  Eigen::MatrixXd frame_jacobian_;  // 6 x nq
  double margin_ = 0.0;
};

/// World-frame Jacobian (3 x nq) of the whole-body CoM, after forwardKinematics(model, root, data, q):
/// column j sums, over the joints driven by q_j, scale * axis x (subtree CoM - joint point) weighted
/// by the subtree's share of the mass (the subtree = the bodies beyond the joint seen from the root).
void centerOfMassJacobian(const Model& model, const FixedRoot& root, const Data<double>& data,
                          Eigen::Ref<Eigen::MatrixXd> J);
/// Its subtree masses and first moments (per body), kept by a caller that evaluates it in a solver
/// callback: sized on the first call, no allocation after.
struct CenterOfMassJacobianWorkspace {
  std::vector<double> mass;
  std::vector<Eigen::Vector3d> moment;
};
/// The same with the caller's workspace (same values).
void centerOfMassJacobian(const Model& model, const FixedRoot& root, const Data<double>& data,
                          Eigen::Ref<Eigen::MatrixXd> J, CenterOfMassJacobianWorkspace& work);

/// Rotation vector (axis * angle, angle in [0, pi]) of a rotation matrix: the SO(3) logarithm.
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R);

}  // namespace contacto
