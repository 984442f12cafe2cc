#include "contacto/motion/ik_task.hpp"

namespace contacto {

int IkTask::rows(int nq) const {
  switch (kind) {
    case IkTaskKind::Pose: return 6;
    case IkTaskKind::Orientation: return 3;
    case IkTaskKind::Position:
    case IkTaskKind::CenterOfMass: return int(axes[0]) + int(axes[1]) + int(axes[2]);
    case IkTaskKind::Posture: return nq;
  }
  return 0;
}

IkTask IkTask::pose(const Model& model, const std::string& link, const Eigen::Matrix3d& rotation,
                    const Eigen::Vector3d& position, const Eigen::Vector3d& point) {
  IkTask t;
  t.kind = IkTaskKind::Pose;
  t.link = model.linkIndex(link);
  t.point = point;
  t.target_rotation = rotation;
  t.target_position = position;
  t.label = link + " pose";
  return t;
}

IkTask IkTask::position(const Model& model, const std::string& link, const Eigen::Vector3d& position,
                        const Eigen::Vector3d& point, std::array<bool, 3> axes) {
  IkTask t;
  t.kind = IkTaskKind::Position;
  t.link = model.linkIndex(link);
  t.point = point;
  t.target_position = position;
  t.axes = axes;
  t.label = link + " position";
  return t;
}

IkTask IkTask::orientation(const Model& model, const std::string& link, const Eigen::Matrix3d& rotation) {
  IkTask t;
  t.kind = IkTaskKind::Orientation;
  t.link = model.linkIndex(link);
  t.target_rotation = rotation;
  t.label = link + " orientation";
  return t;
}

IkTask IkTask::centerOfMass(const Eigen::Vector3d& position, std::array<bool, 3> axes) {
  IkTask t;
  t.kind = IkTaskKind::CenterOfMass;
  t.target_position = position;
  t.axes = axes;
  t.label = "CoM";
  return t;
}

IkTask IkTask::posture(const Eigen::VectorXd& q_ref, double weight) {
  IkTask t;
  t.kind = IkTaskKind::Posture;
  t.priority = IkPriority::Soft;
  t.posture_reference = q_ref;
  t.weight = weight;
  t.label = "posture";
  return t;
}

IkTask IkTask::soft(double w) const {
  IkTask t = *this;
  t.priority = IkPriority::Soft;
  t.weight = w;
  return t;
}

IkTask IkTask::hard(double w) const {
  IkTask t = *this;
  t.priority = IkPriority::Hard;
  t.weight = w;
  return t;
}

}  // namespace contacto
