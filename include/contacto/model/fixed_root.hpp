#pragma once
// The fixed root of the kinematics (paper Sec. III): one contact body (a support foot) is fixed in
// the world and every other body follows from it by forward kinematics, walking the body tree from
// the root; joints on the path from the root to the URDF root are traversed backwards. Building a
// FixedRoot only reorders the model's tree (no re-parsing), so changing the root is cheap.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/model/model.hpp"

namespace contacto {

/// One step of the traversal: the pose of `body` follows from the pose of `parent` (the body one
/// step closer to the root) through a moving joint:
///   T_body = T_parent * A * M(theta) * B,   theta = scale * q[coordinate] + bias,
/// with M a rotation about `axis` (revolute) or a translation along it (prismatic). For a joint
/// traversed as in the URDF, A = joint placement, B = identity; traversed backwards,
/// A = identity, B = inverse placement and theta is negated.
struct TraversalStep {
  std::size_t body = 0, parent = 0, edge = 0;
  bool reversed = false;
  bool prismatic = false;
  int coordinate = 0;
  double scale = 1.0, bias = 0.0;
  Eigen::Matrix3d rot_a = Eigen::Matrix3d::Identity(), rot_b = Eigen::Matrix3d::Identity();
  Eigen::Vector3d trans_a = Eigen::Vector3d::Zero(), trans_b = Eigen::Vector3d::Zero();
  bool has_rot_a = false, has_rot_b = false, has_trans_a = false, has_trans_b = false;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< in the frame after A
  int axis_kind = -1;  ///< 0/1/2: axis is +e_x/+e_y/+e_z (fast path); -1: general axis
};

/// A root link fixed at a world pose, with the traversal order of the bodies from it.
class FixedRoot {
 public:
  /// Root `root_link` (any URDF link) at world pose `world_pose`. Throws InputError for an unknown link.
  FixedRoot(const Model& model, const std::string& root_link, const Eigen::Isometry3d& world_pose);
  FixedRoot(const Model& model, std::size_t root_link, const Eigen::Isometry3d& world_pose);

  std::size_t rootLink() const { return root_link_; }
  std::size_t rootBody() const { return root_body_; }
  /// World pose of the root link (as given).
  const Eigen::Isometry3d& rootLinkPose() const { return root_link_pose_; }
  /// World pose of the root body frame (= root link pose * inverse(link placement in its body)).
  const Eigen::Isometry3d& rootBodyPose() const { return root_body_pose_; }

  /// Bodies other than the root in traversal order (every step's parent comes before it).
  const std::vector<TraversalStep>& steps() const { return steps_; }
  /// For each body: index into steps() of the step that reaches it, -1 for the root body.
  const std::vector<int>& stepOfBody() const { return step_of_body_; }
  /// Number of bodies of the model this root was built for (consistency check in algorithms).
  std::size_t nbodies() const { return step_of_body_.size(); }

 private:
  std::size_t root_link_ = 0, root_body_ = 0;
  Eigen::Isometry3d root_link_pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d root_body_pose_ = Eigen::Isometry3d::Identity();
  std::vector<TraversalStep> steps_;
  std::vector<int> step_of_body_;
};

}  // namespace contacto
