#pragma once
// Momentum and the Newton–Euler wrench d_f = [F; M_O] of the whole robot (paper eq. (8),
// docs/forces.md), moments about the fixed world origin O, gravity g = model.gravity():
//   F   = sum_i m_i (c_i'' - g)
//   M_O = sum_i [ m_i c_i x (c_i'' - g) + I_i^w w_i' + w_i x (I_i^w w_i) ]
// i.e. d_f = d/dt (momentum about O) - gravity wrench. Templated on the scalar.
#include <cstddef>

#include <Eigen/Core>

#include "contacto/model/data.hpp"
#include "contacto/model/detail/small_ops.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"

namespace contacto {

template <class Scalar>
using Vector6 = Eigen::Matrix<Scalar, 6, 1>;

namespace detail {
inline bool hasInertia(const Body& b) { return b.mass > 0.0 || b.inertia.trace() > 0.0; }
}  // namespace detail

/// Total momentum [P; L_point] (linear; angular about the world point `point`), after
/// forwardKinematics(model, root, data, q, qdot).
template <class Scalar>
Vector6<Scalar> momentum(const Model& model, const Data<Scalar>& data, const Vector3<Scalar>& point) {
  using namespace detail;
  Vector3<Scalar> P = zeroVector<Scalar>(), L = zeroVector<Scalar>();
  const auto& bodies = model.bodies();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Body& body = bodies[b];
    if (!hasInertia(body)) continue;
    const Vector3<Scalar>& w = data.angular_velocity[b];
    const Vector3<Scalar>& c = data.com[b];
    const Vector3<Scalar> vc = data.linear_velocity[b] + cross(w, c);  // velocity of the CoM
    const Vector3<Scalar> mv(vc[0] * body.mass, vc[1] * body.mass, vc[2] * body.mass);
    P += mv;
    const Vector3<Scalar> r = c - point;
    // I^w w = R I R^T w
    const Vector3<Scalar> Iw = mul(data.rotation[b], constMul(body.inertia, mulTransposed(data.rotation[b], w)));
    L += cross(r, mv) + Iw;
  }
  Vector6<Scalar> h;
  h << P, L;
  return h;
}

/// Gravity wrench [M g; M c x g] about the world origin (after forwardKinematics).
template <class Scalar>
Vector6<Scalar> gravityWrench(const Model& model, const Data<Scalar>& data) {
  const Vector3<Scalar> c = centerOfMass(model, data);
  const Eigen::Vector3d Mg = model.totalMass() * model.gravity();
  Vector6<Scalar> w;
  w << Scalar(Mg[0]), Scalar(Mg[1]), Scalar(Mg[2]), detail::cross(c, detail::castVector<Scalar>(Mg));
  return w;
}

/// Newton–Euler wrench d_f = [F; M_O] after forwardKinematics(model, root, data, q, qdot, qddot).
template <class Scalar>
Vector6<Scalar> newtonEulerWrench(const Model& model, const Data<Scalar>& data) {
  using namespace detail;
  Vector3<Scalar> F = zeroVector<Scalar>(), M = zeroVector<Scalar>();
  const auto& bodies = model.bodies();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Body& body = bodies[b];
    if (!hasInertia(body)) continue;
    const Vector3<Scalar>& w = data.angular_velocity[b];
    const Vector3<Scalar>& wd = data.angular_acceleration[b];
    const Vector3<Scalar>& c = data.com[b];
    const Matrix3<Scalar>& R = data.rotation[b];
    // Classical acceleration of the CoM from the spatial acceleration at the origin:
    // c'' = a_O + w' x c + w x (v_O + w x c).
    const Vector3<Scalar> vc = data.linear_velocity[b] + cross(w, c);
    const Vector3<Scalar> ac = data.linear_acceleration[b] + cross(wd, c) + cross(w, vc);
    const Eigen::Vector3d& g = model.gravity();
    const Vector3<Scalar> Fi((ac[0] - g[0]) * body.mass, (ac[1] - g[1]) * body.mass, (ac[2] - g[2]) * body.mass);
    F += Fi;
    // I^w w' + w x I^w w = R (I b' + b x I b) with b = R^T w, b' = R^T w' (rotation-invariant cross).
    const Vector3<Scalar> bw = mulTransposed(R, w), bwd = mulTransposed(R, wd);
    const Vector3<Scalar> Ib = constMul(body.inertia, bw);
    const Vector3<Scalar> rot = mul(R, Vector3<Scalar>(constMul(body.inertia, bwd) + cross(bw, Ib)));
    M += cross(c, Fi) + rot;
  }
  Vector6<Scalar> d;
  d << F, M;
  return d;
}

/// Convenience: runs forwardKinematics with velocities and accelerations, then newtonEulerWrench.
template <class Scalar, class D1, class D2, class D3>
Vector6<Scalar> newtonEulerWrench(const Model& model, const FixedRoot& root, Data<Scalar>& data,
                                  const Eigen::MatrixBase<D1>& q, const Eigen::MatrixBase<D2>& qd,
                                  const Eigen::MatrixBase<D3>& qdd) {
  forwardKinematics(model, root, data, q, qd, qdd);
  return newtonEulerWrench(model, data);
}

}  // namespace contacto
