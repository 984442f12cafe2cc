#pragma once
// Tasks of the whole-body IK. A task is a residual r(q) with a Jacobian; hard tasks are met
// exactly (to the solver tolerance), soft tasks are minimized in the null space of the hard ones
// (see constrained_least_squares.hpp). Typical use, double support from a fixed right foot:
//   hard: IkTask::pose(left sole), IkTask::centerOfMass(target)    soft: IkTask::posture(q_ref)
#include <array>
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "contacto/model/model.hpp"

namespace contacto {

/// What a task constrains.
enum class IkTaskKind {
  Pose,          ///< 6D: position of a link point (3) and link orientation (3)
  Position,      ///< 3D position of a link point (masked axes allowed)
  Orientation,   ///< 3D orientation of a link
  CenterOfMass,  ///< whole-body CoM (masked axes allowed, e.g. xy only)
  Posture,       ///< q - q_ref, per-joint weights (regularization)
};

/// Whether a task is met exactly or minimized.
enum class IkPriority { Hard, Soft };

/// One IK task. Build with the factories below; fields are public for inspection.
struct IkTask {
  IkTaskKind kind = IkTaskKind::Posture;
  IkPriority priority = IkPriority::Hard;
  std::size_t link = 0;                                  ///< Pose / Position / Orientation: Model::linkIndex
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       ///< point in the link frame (Pose / Position)
  Eigen::Vector3d target_position = Eigen::Vector3d::Zero();            ///< world target (point or CoM)
  Eigen::Matrix3d target_rotation = Eigen::Matrix3d::Identity();        ///< world target rotation of the link
  std::array<bool, 3> axes{true, true, true};            ///< Position / CoM: which world axes are constrained
  double weight = 1.0;                                   ///< residual rows are scaled by sqrt(weight)
  Eigen::VectorXd posture_reference;                     ///< Posture: q_ref (size nq)
  Eigen::VectorXd posture_weights;                       ///< Posture: per-joint weights (size nq), empty = all 1
  std::string label;                                     ///< for reports ("LLEG_LINK5 pose", "CoM", ...)

  /// Rows this task contributes.
  [[nodiscard]] int rows(int nq) const;

  /// Holds `link`'s frame (origin at `point` in the link frame) at the world pose (R, p of the point).
  static IkTask pose(const Model& model, const std::string& link, const Eigen::Matrix3d& rotation,
                     const Eigen::Vector3d& position, const Eigen::Vector3d& point = Eigen::Vector3d::Zero());
  static IkTask position(const Model& model, const std::string& link, const Eigen::Vector3d& position,
                         const Eigen::Vector3d& point = Eigen::Vector3d::Zero(),
                         std::array<bool, 3> axes = {true, true, true});
  static IkTask orientation(const Model& model, const std::string& link, const Eigen::Matrix3d& rotation);
  static IkTask centerOfMass(const Eigen::Vector3d& position, std::array<bool, 3> axes = {true, true, true});
  /// Soft regularization toward q_ref with an overall weight (per-joint weights all 1).
  static IkTask posture(const Eigen::VectorXd& q_ref, double weight = 1e-2);

  /// Returns a copy with the given priority / weight (chainable: IkTask::pose(...).soft()).
  [[nodiscard]] IkTask soft(double w = 1.0) const;
  [[nodiscard]] IkTask hard(double w = 1.0) const;
};

}  // namespace contacto
