#pragma once
// Forward kinematics from a fixed root (paper Sec. III), templated on the scalar:
// world pose of every body and link frame, centre of mass, contact point positions, and (double)
// frame Jacobians. Optional velocity / acceleration passes propagate spatial velocities expressed
// at the world origin (Featherstone, world coordinates), used by momentum and Newton–Euler.
// All functions write into / read from a Data<Scalar> and allocate nothing.
#include <cmath>
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/detail/small_ops.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/pose.hpp"

namespace contacto {

namespace detail {

inline void checkSizes(const Model& model, const FixedRoot& root, std::size_t data_bodies, Eigen::Index qsize,
                       const char* what) {
  if (root.nbodies() != model.nbodies() || data_bodies != model.nbodies())
    throw NumericError(std::string(what) + ": FixedRoot / Data were built for another model");
  if (qsize != model.nq())
    throw NumericError(std::string(what) + ": expected a vector of size nq = " + std::to_string(model.nq()) +
                       ", got " + std::to_string(qsize));
}

/// Position pass on a raw array of nq joint values.
template <class S, class QVec>
void forwardPositions(const Model& model, const FixedRoot& root, Data<S>& data, const QVec& q) {
  const auto& bodies = model.bodies();
  const std::size_t rb = root.rootBody();
  data.rotation[rb] = castMatrix<S>(root.rootBodyPose().linear());
  data.translation[rb] = castVector<S>(root.rootBodyPose().translation());
  data.com[rb] = data.translation[rb] + mulConst(data.rotation[rb], bodies[rb].com);
  for (const TraversalStep& st : root.steps()) {
    const Matrix3<S>& Rp = data.rotation[st.parent];
    const Vector3<S>& pp = data.translation[st.parent];
    // Frame J after the constant part A.
    Matrix3<S> RJ = st.has_rot_a ? mulConst(Rp, st.rot_a) : Rp;
    Vector3<S> pJ = st.has_trans_a ? Vector3<S>(pp + mulConst(Rp, st.trans_a)) : pp;
    const S theta = q[st.coordinate] * st.scale + st.bias;
    data.joint_value[st.body] = theta;
    const Vector3<S> axisW = mulConst(RJ, st.axis);
    data.axis[st.body] = axisW;
    data.joint_point[st.body] = pJ;
    Matrix3<S> RM;
    Vector3<S> pM;
    if (st.prismatic) {
      RM = RJ;
      pM = pJ + scaled(axisW, theta);
    } else {
      S s, c;
      sinCos(theta, s, c);
      RM = st.axis_kind >= 0 ? mulAxisRotation(RJ, st.axis_kind, c, s) : mul(RJ, axisRotation<S>(st.axis, c, s));
      pM = pJ;
    }
    Matrix3<S>& Rc = data.rotation[st.body];
    Vector3<S>& pc = data.translation[st.body];
    Rc = st.has_rot_b ? mulConst(RM, st.rot_b) : RM;
    pc = st.has_trans_b ? Vector3<S>(pM + mulConst(RM, st.trans_b)) : pM;
    data.com[st.body] = pc + mulConst(Rc, bodies[st.body].com);
  }
}

/// Velocity pass (needs the position pass): spatial velocities (w, v_O) of every body.
template <class S, class QVec>
void forwardVelocities(const FixedRoot& root, Data<S>& data, const QVec& qd) {
  const std::size_t rb = root.rootBody();
  data.angular_velocity[rb] = zeroVector<S>();
  data.linear_velocity[rb] = zeroVector<S>();
  for (const TraversalStep& st : root.steps()) {
    const S rate = qd[st.coordinate] * st.scale;
    const Vector3<S>& s = data.axis[st.body];
    if (st.prismatic) {
      data.angular_velocity[st.body] = data.angular_velocity[st.parent];
      data.linear_velocity[st.body] = data.linear_velocity[st.parent] + scaled(s, rate);
    } else {
      // Motion subspace of a revolute joint at the world origin: S = (s, j x s).
      const Vector3<S> js = cross(data.joint_point[st.body], s);
      data.angular_velocity[st.body] = data.angular_velocity[st.parent] + scaled(s, rate);
      data.linear_velocity[st.body] = data.linear_velocity[st.parent] + scaled(js, rate);
    }
  }
}

/// Acceleration pass (needs the velocity pass): A_c = A_p + S qdd + V_c x S qd.
template <class S, class QVec, class QdVec>
void forwardAccelerations(const FixedRoot& root, Data<S>& data, const QVec& qd, const QdVec& qdd) {
  const std::size_t rb = root.rootBody();
  data.angular_acceleration[rb] = zeroVector<S>();
  data.linear_acceleration[rb] = zeroVector<S>();
  for (const TraversalStep& st : root.steps()) {
    const S rate = qd[st.coordinate] * st.scale;
    const S acc = qdd[st.coordinate] * st.scale;
    const Vector3<S>& s = data.axis[st.body];
    const Vector3<S>& w = data.angular_velocity[st.body];
    const Vector3<S>& v = data.linear_velocity[st.body];
    if (st.prismatic) {
      const Vector3<S> sq = scaled(s, rate);
      data.angular_acceleration[st.body] = data.angular_acceleration[st.parent];
      data.linear_acceleration[st.body] = data.linear_acceleration[st.parent] + scaled(s, acc) + cross(w, sq);
    } else {
      const Vector3<S> js = cross(data.joint_point[st.body], s);
      const Vector3<S> sq = scaled(s, rate), jsq = scaled(js, rate);
      // Spatial motion cross product (w, v) x (a, b) = (w x a, w x b + v x a).
      data.angular_acceleration[st.body] = data.angular_acceleration[st.parent] + scaled(s, acc) + cross(w, sq);
      data.linear_acceleration[st.body] =
          data.linear_acceleration[st.parent] + scaled(js, acc) + cross(w, jsq) + cross(v, sq);
    }
  }
}

}  // namespace detail

/// Forward kinematics: world pose of every body (data.rotation, data.translation, data.com).
/// q: the nq independent joint coordinates (Model::jointNames() order), scalar = Scalar.
template <class Scalar, class Derived>
void forwardKinematics(const Model& model, const FixedRoot& root, Data<Scalar>& data,
                       const Eigen::MatrixBase<Derived>& q) {
  detail::checkSizes(model, root, data.nbodies, q.size(), "forwardKinematics(q)");
  detail::forwardPositions(model, root, data, q.derived());
}

/// Forward kinematics and body velocities (data.angular_velocity, data.linear_velocity).
template <class Scalar, class D1, class D2>
void forwardKinematics(const Model& model, const FixedRoot& root, Data<Scalar>& data,
                       const Eigen::MatrixBase<D1>& q, const Eigen::MatrixBase<D2>& qd) {
  detail::checkSizes(model, root, data.nbodies, q.size(), "forwardKinematics(q, qdot)");
  detail::checkSizes(model, root, data.nbodies, qd.size(), "forwardKinematics(q, qdot)");
  detail::forwardPositions(model, root, data, q.derived());
  detail::forwardVelocities(root, data, qd.derived());
}

/// Forward kinematics, velocities and accelerations (adds data.angular_acceleration, data.linear_acceleration).
template <class Scalar, class D1, class D2, class D3>
void forwardKinematics(const Model& model, const FixedRoot& root, Data<Scalar>& data,
                       const Eigen::MatrixBase<D1>& q, const Eigen::MatrixBase<D2>& qd,
                       const Eigen::MatrixBase<D3>& qdd) {
  detail::checkSizes(model, root, data.nbodies, q.size(), "forwardKinematics(q, qdot, qddot)");
  detail::checkSizes(model, root, data.nbodies, qd.size(), "forwardKinematics(q, qdot, qddot)");
  detail::checkSizes(model, root, data.nbodies, qdd.size(), "forwardKinematics(q, qdot, qddot)");
  detail::forwardPositions(model, root, data, q.derived());
  detail::forwardVelocities(root, data, qd.derived());
  detail::forwardAccelerations(root, data, qd.derived(), qdd.derived());
}

/// World pose of a link frame (after forwardKinematics).
template <class Scalar>
Pose<Scalar> framePose(const Model& model, const Data<Scalar>& data, std::size_t link) {
  const LinkInfo& l = model.links()[link];
  const Matrix3<Scalar>& R = data.rotation[l.body];
  return {detail::mulConst(R, Eigen::Matrix3d(l.placement.linear())),
          data.translation[l.body] + detail::mulConst(R, Eigen::Vector3d(l.placement.translation()))};
}

/// World pose of the URDF's own root link (the floating base written to outputs).
template <class Scalar>
Pose<Scalar> urdfRootPose(const Model& model, const Data<Scalar>& data) {
  return framePose(model, data, model.urdfRootLinkIndex());
}

/// World position of a point attached to a link (after forwardKinematics).
template <class Scalar>
Vector3<Scalar> pointPosition(const Model& model, const Data<Scalar>& data, const LinkPoint& point) {
  const LinkInfo& l = model.links()[point.link];
  const Eigen::Vector3d in_body = l.placement * point.point;
  return data.translation[l.body] + detail::mulConst(data.rotation[l.body], in_body);
}

/// Whole-body centre of mass in the world (after forwardKinematics). Requires totalMass() > 0.
template <class Scalar>
Vector3<Scalar> centerOfMass(const Model& model, const Data<Scalar>& data) {
  Vector3<Scalar> c = detail::zeroVector<Scalar>();
  const auto& bodies = model.bodies();
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (bodies[b].mass > 0.0)
      for (int k = 0; k < 3; ++k) c[k] = c[k] + data.com[b][k] * bodies[b].mass;
  const double inv = 1.0 / model.totalMass();
  return Vector3<Scalar>(c[0] * inv, c[1] * inv, c[2] * inv);
}

/// World pose of `link` when the URDF root link is at `base_pose` and the joints at q (double).
/// Setup helper (allocates a Data): gives a support foot the world pose it has at a posture, to
/// build FixedRoot(model, foot, linkPoseFromBase(model, foot, base_pose, q_halfsitting)).
Eigen::Isometry3d linkPoseFromBase(const Model& model, std::size_t link, const Eigen::Isometry3d& base_pose,
                                   const Eigen::VectorXd& q);

/// Geometric Jacobian (double) of a point attached to `link`, at `point_in_link`, with respect to q:
/// J (6 x nq) maps qdot to [linear velocity of the point; angular velocity of the link], world
/// coordinates, the root being fixed. Needs forwardKinematics on `data`. No allocation.
void frameJacobian(const Model& model, const FixedRoot& root, const Data<double>& data, std::size_t link,
                   const Eigen::Vector3d& point_in_link, Eigen::Ref<Eigen::MatrixXd> J);

}  // namespace contacto
