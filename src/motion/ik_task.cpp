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

namespace {

/// A task of `kind` on `link` (at `point` in its frame), labelled "<link> <what>".
IkTask linkTask(IkTaskKind kind, const Model& model, const std::string& link, const char* what,
                const Eigen::Vector3d& point = Eigen::Vector3d::Zero()) {
  IkTask t;
  t.kind = kind;
  t.link = model.linkIndex(link);
  t.point = point;
  t.label = link + " " + what;
  return t;
}

/// `task` with priority `priority` and weight `weight`.
IkTask prioritized(IkTask task, IkPriority priority, double weight) {
  task.priority = priority;
  task.weight = weight;
  return task;
}

}  // namespace

IkTask IkTask::pose(const Model& model, const std::string& link, const Eigen::Matrix3d& rotation,
                    const Eigen::Vector3d& position, const Eigen::Vector3d& point) {
  IkTask t = linkTask(IkTaskKind::Pose, model, link, "pose", point);
  t.target_rotation = rotation;
  t.target_position = position;
  return t;
}

IkTask IkTask::position(const Model& model, const std::string& link, const Eigen::Vector3d& position,
                        const Eigen::Vector3d& point, std::array<bool, 3> axes) {
  IkTask t = linkTask(IkTaskKind::Position, model, link, "position", point);
  t.target_position = position;
  t.axes = axes;
  return t;
}

IkTask IkTask::orientation(const Model& model, const std::string& link, const Eigen::Matrix3d& rotation) {
  IkTask t = linkTask(IkTaskKind::Orientation, model, link, "orientation");
  t.target_rotation = rotation;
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

IkTask IkTask::soft(double w) const { return prioritized(*this, IkPriority::Soft, w); }

IkTask IkTask::hard(double w) const { return prioritized(*this, IkPriority::Hard, w); }

}  // namespace contacto
