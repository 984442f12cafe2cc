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
        axis(nbodies), joint_point(nbodies), joint_value(nbodies),
        angular_velocity(nbodies), linear_velocity(nbodies),
        angular_acceleration(nbodies), linear_acceleration(nbodies),
        subtree_force(nbodies), subtree_moment(nbodies),
        q(static_cast<std::size_t>(model.nq())), qd(q.size()), qdd(q.size()) {}

  std::size_t nbodies;
  // --- forwardKinematics ---
  Vec<Matrix3<Scalar>> rotation;     ///< R_i: body frame -> world
  Vec<Vector3<Scalar>> translation;  ///< world position of the body frame origin
  Vec<Vector3<Scalar>> com;          ///< world position of the body's centre of mass
  Vec<Vector3<Scalar>> axis;         ///< world joint axis of the step reaching the body (traversal direction)
  Vec<Vector3<Scalar>> joint_point;   ///< a world point on that joint axis
  std::vector<Scalar> joint_value;    ///< theta of that step (sign of the traversal direction)
  // --- forwardKinematics with velocities / accelerations: spatial quantities at the world origin ---
  Vec<Vector3<Scalar>> angular_velocity;      ///< w_i
  Vec<Vector3<Scalar>> linear_velocity;       ///< velocity of the body point currently at the world origin
  Vec<Vector3<Scalar>> angular_acceleration;  ///< w_i'
  Vec<Vector3<Scalar>> linear_acceleration;   ///< spatial (not classical) linear acceleration at the origin
  // --- jointTorques: wrench [F; M_O] needed by the bodies beyond each body's joint (backward pass) ---
  Vec<Vector3<Scalar>> subtree_force;
  Vec<Vector3<Scalar>> subtree_moment;  ///< about the world origin
  // --- joint-space buffers (size nq) for callers that build q, qdot, qddot in place (expandOnInterval) ---
  std::vector<Scalar> q, qd, qdd;
  // --- expandOnInterval(BSpline): polynomial piece of q (sized on first use, then reused) ---
  Eigen::MatrixXd polynomial_buffer, taylor_buffer;
};

}  // namespace contacto
