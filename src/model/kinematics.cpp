#include "contacto/model/kinematics.hpp"

namespace contacto {

Eigen::Isometry3d linkPoseFromBase(const Model& model, std::size_t link, const Eigen::Isometry3d& base_pose,
                                   const Eigen::VectorXd& q) {
  if (link >= model.nlinks()) throw NumericError("linkPoseFromBase: link index out of range");
  const FixedRoot base(model, model.urdfRootLinkIndex(), base_pose);
  Data<double> data(model);
  forwardKinematics(model, base, data, q);
  return toIsometry(framePose(model, data, link));
}

void frameJacobian(const Model& model, const FixedRoot& root, const Data<double>& data, std::size_t link,
                   const Eigen::Vector3d& point_in_link, Eigen::Ref<Eigen::MatrixXd> J) {
  if (J.rows() != 6 || J.cols() != model.nq())
    throw NumericError("frameJacobian: expected a 6 x nq = 6 x " + std::to_string(model.nq()) + " matrix");
  if (link >= model.nlinks()) throw NumericError("frameJacobian: link index out of range");
  J.setZero();
  const Eigen::Vector3d p = pointPosition(model, data, LinkPoint{link, point_in_link});
  // Walk from the point's body towards the root: each joint on the way moves the point.
  std::size_t b = model.links()[link].body;
  while (b != root.rootBody()) {
    const TraversalStep& st = root.steps()[static_cast<std::size_t>(root.stepOfBody()[b])];
    const Eigen::Vector3d& s = data.axis[b];
    if (st.prismatic) {
      J.block<3, 1>(0, st.coordinate) += st.scale * s;
    } else {
      J.block<3, 1>(0, st.coordinate) += st.scale * s.cross(p - data.joint_point[b]);
      J.block<3, 1>(3, st.coordinate) += st.scale * s;
    }
    b = st.parent;
  }
}

}  // namespace contacto
