#pragma once
// Reusable workspace of the kinematics/dynamics algorithms (Pinocchio's Data): all buffers are
// sized once from the Model, algorithms write into them and allocate nothing.
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "contacto/model/model.hpp"
#include "contacto/model/pose.hpp"

namespace contacto {

/// Workspace for one scalar type (double, or contacto::Jet<K> for Taylor expansions).
/// All per-body quantities are in world coordinates and indexed by body (Model::bodies()).
template <class Scalar>
struct Data {
  template <class T>
  using Vec = std::vector<T, Eigen::aligned_allocator<T>>;

  explicit Data(const Model& model)
      : nbodies(model.nbodies()),
        rotation(nbodies), translation(nbodies), com(nbodies),
        axis(nbodies), jointPoint(nbodies), jointValue(nbodies),
        angularVelocity(nbodies), linearVelocity(nbodies),
        angularAcceleration(nbodies), linearAcceleration(nbodies),
        subtreeForce(nbodies), subtreeMoment(nbodies),
        q(static_cast<std::size_t>(model.nq())), qd(q.size()), qdd(q.size()) {}

  std::size_t nbodies;
  // --- forwardKinematics ---
  Vec<Matrix3<Scalar>> rotation;     ///< R_i: body frame -> world
  Vec<Vector3<Scalar>> translation;  ///< world position of the body frame origin
  Vec<Vector3<Scalar>> com;          ///< world position of the body's centre of mass
  Vec<Vector3<Scalar>> axis;         ///< world joint axis of the step reaching the body (traversal direction)
  Vec<Vector3<Scalar>> jointPoint;   ///< a world point on that joint axis
  std::vector<Scalar> jointValue;    ///< theta of that step (sign of the traversal direction)
  // --- forwardKinematics with velocities / accelerations: spatial quantities at the world origin ---
  Vec<Vector3<Scalar>> angularVelocity;      ///< w_i
  Vec<Vector3<Scalar>> linearVelocity;       ///< velocity of the body point currently at the world origin
  Vec<Vector3<Scalar>> angularAcceleration;  ///< w_i'
  Vec<Vector3<Scalar>> linearAcceleration;   ///< spatial (not classical) linear acceleration at the origin
  // --- jointTorques: wrench [F; M_O] needed by the bodies beyond each body's joint (backward pass) ---
  Vec<Vector3<Scalar>> subtreeForce;
  Vec<Vector3<Scalar>> subtreeMoment;  ///< about the world origin
  // --- joint-space buffers (size nq) for callers that build q, qdot, qddot in place (expandOnInterval) ---
  std::vector<Scalar> q, qd, qdd;
  // --- expandOnInterval(BSpline): polynomial piece of q (sized on first use, then reused) ---
  Eigen::MatrixXd polynomialBuffer, taylorBuffer;
};

}  // namespace contacto
