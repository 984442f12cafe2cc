#include "contacto/trajectory/goals.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/motion/whole_body_ik.hpp"

namespace contacto {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

void checkSpline(const Model& model, const BSpline& q, double s, const char* where) {
  if (q.dimension() != model.nq())
    throw NumericError(std::string(where) + ": joint spline dimension " + std::to_string(q.dimension()) +
                       ", expected nq = " + std::to_string(model.nq()));
  if (!(s >= q.t0() && s <= q.t1()))
    throw NumericError(std::string(where) + ": time " + std::to_string(s) + " outside the spline's [" +
                       std::to_string(q.t0()) + ", " + std::to_string(q.t1()) + "]");
}

}  // namespace

Eigen::Matrix3d inverseLeftJacobianSO3(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  if (!(theta < M_PI)) throw NumericError("inverseLeftJacobianSO3: rotation angle " + std::to_string(theta) + " >= pi");
  const Eigen::Matrix3d S = skew(phi);
  // J_l^{-1} = I - S / 2 + c S^2, c = 1 / theta^2 - (1 + cos theta) / (2 theta sin theta) -> 1/12.
  const double c = theta < 1e-4 ? 1.0 / 12.0 + theta * theta / 720.0
                                : 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * S + c * S * S;
}

GoalValue centerOfMassOffsetGoal(const Model& model, const FixedRoot& root, const BSpline& q,
                                 const Eigen::Vector3d& offset, double s_start, double s_end) {
  checkSpline(model, q, s_start, "centerOfMassOffsetGoal");
  checkSpline(model, q, s_end, "centerOfMassOffsetGoal");
  const int nq = model.nq(), p = q.degree();
  Data<double> data(model);
  Eigen::MatrixXd Jc(3, nq);
  Eigen::VectorXd N(p + 1);
  GoalValue g;
  g.value = -offset;
  // The control points acting at either time (nonzero basis functions), ascending.
  for (double s : {s_start, s_end}) {
    int first = 0;
    q.basisFunctions(s, 0, first, N);
    for (int k = 0; k <= p; ++k)
      if (N[k] != 0.0) g.control_points.push_back(first + k);
  }
  std::sort(g.control_points.begin(), g.control_points.end());
  g.control_points.erase(std::unique(g.control_points.begin(), g.control_points.end()), g.control_points.end());
  g.jacobian = Eigen::MatrixXd::Zero(3, static_cast<Eigen::Index>(g.control_points.size()) * nq);
  for (int end = 0; end < 2; ++end) {
    const double s = end ? s_end : s_start;
    const double sign = end ? 1.0 : -1.0;
    forwardKinematics(model, root, data, q.evaluate(s));
    g.value += sign * centerOfMass(model, data);
    centerOfMassJacobian(model, root, data, Jc);
    int first = 0;
    q.basisFunctions(s, 0, first, N);
    for (int k = 0; k <= p; ++k) {
      if (N[k] == 0.0) continue;
      std::size_t block = 0;
      while (g.control_points[block] != first + k) ++block;
      g.jacobian.middleCols(static_cast<Eigen::Index>(block) * nq, nq) += sign * N[k] * Jc;
    }
  }
  return g;
}

GoalValue framePoseGoal(const Model& model, const FixedRoot& root, const BSpline& q, std::size_t link,
                        const Eigen::Vector3d& point_in_link, double s, const Eigen::Isometry3d& target) {
  checkSpline(model, q, s, "framePoseGoal");
  if (link >= model.nlinks()) throw NumericError("framePoseGoal: link index out of range");
  const int nq = model.nq(), p = q.degree();
  Data<double> data(model);
  forwardKinematics(model, root, data, q.evaluate(s));
  const Pose<double> pose = framePose(model, data, link);
  const Eigen::Vector3d position = pose.translation + pose.rotation * point_in_link;
  const Eigen::Vector3d phi = rotationLog(pose.rotation * target.linear().transpose());
  Eigen::MatrixXd Jf(6, nq);
  frameJacobian(model, root, data, link, point_in_link, Jf);  // [linear velocity of the point; angular]
  Eigen::MatrixXd Jq(6, nq);
  Jq.topRows(3) = Jf.topRows(3);
  Jq.bottomRows(3) = inverseLeftJacobianSO3(phi) * Jf.bottomRows(3);
  GoalValue g;
  g.value.resize(6);
  g.value << position - target.translation(), phi;
  Eigen::VectorXd N(p + 1);
  int first = 0;
  q.basisFunctions(s, 0, first, N);
  g.jacobian.resize(6, static_cast<Eigen::Index>(p + 1) * nq);
  for (int k = 0; k <= p; ++k) {
    g.control_points.push_back(first + k);
    g.jacobian.middleCols(static_cast<Eigen::Index>(k) * nq, nq) = N[k] * Jq;
  }
  return g;
}

}  // namespace contacto
