#pragma once
// Joint torques from the lower rows of the dynamics (TRAJECTORY.md, "Torques from the lower rows"):
// a backward pass over the body tree from the leaves to the fixed root, as in RNEA's backward
// sweep. For the step that reaches body b through a joint with world axis s through the point o,
// the bodies beyond it (the subtree S_b of the traversal from the root) need the wrench
//
//   W_b = sum_{c in S_b} [ m_c (c_c'' - g) ; m_c c_c x (c_c'' - g) + I_c^w w_c' + w_c x I_c^w w_c ]
//         - sum_{contact points k on S_b} [ f_k ; p_k x f_k ]            (moments about the origin)
//
// and the joint supplies its component along the joint's motion: revolute s . (M_b - o x F_b),
// prismatic s . F_b. The generalized force of coordinate i is the sum over the steps driven by i of
// scale * that component (scale: the step's d theta / d q_i, -1 for a joint that re-rooting at the
// sole traverses backwards, the mimic multiplier for mimic joints). This is the URDF convention
// (the effort the parent link applies on the child about +axis, what a floating-base inverse
// dynamics with the contact forces as external forces returns): power balance
// sum_i tau_i q_i' = d/dt(kinetic energy) - gravity power - contact power, whatever the root.
// What is left at the root body, d_f - sum_k A(p_k) f_k, is the six free-flyer rows of that inverse
// dynamics (eq. (8): zero for forces satisfying Newton-Euler).
//
// Templated on the scalar (double, Jet<K>): run after forwardKinematics (or expandOnInterval) has
// filled the Data; allocates nothing.
#include <cstddef>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/detail/small_ops.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"

namespace contacto {

/// Which terms of the body wrenches enter jointTorques.
enum class TorqueTerms {
  /// Inertia (needs the velocity and acceleration passes), gravity and contact forces.
  All,
  /// Gravity and contact forces only (needs the position pass only): the static torques.
  Static,
  /// Inertia only, no gravity, no contact forces (velocity and acceleration passes).
  Inertial,
};

namespace detail {

/// Per-body wrench [m (c'' - g); m c x (c'' - g) + I^w w' + w x I^w w] (moments about the origin),
/// with `inertial` selecting the c'', w', w terms (false: the gravity wrench's negative only).
template <class S>
void bodyWrench(const Body& body, const Data<S>& data, std::size_t b, const Eigen::Vector3d& gravity, bool inertial,
                bool with_gravity, Vector3<S>& F, Vector3<S>& M) {
  const Vector3<S>& c = data.com[b];
  if (inertial) {
    const Vector3<S>& w = data.angular_velocity[b];
    const Vector3<S>& wd = data.angular_acceleration[b];
    const Matrix3<S>& R = data.rotation[b];
    const Vector3<S> vc = data.linear_velocity[b] + cross(w, c);
    const Vector3<S> ac = data.linear_acceleration[b] + cross(wd, c) + cross(w, vc);
    const double gx = with_gravity ? gravity[0] : 0.0, gy = with_gravity ? gravity[1] : 0.0,
                 gz = with_gravity ? gravity[2] : 0.0;
    F = Vector3<S>((ac[0] - gx) * body.mass, (ac[1] - gy) * body.mass, (ac[2] - gz) * body.mass);
    const Vector3<S> bw = mulTransposed(R, w), bwd = mulTransposed(R, wd);
    const Vector3<S> Ib = constMul(body.inertia, bw);
    M = cross(c, F) + mul(R, Vector3<S>(constMul(body.inertia, bwd) + cross(bw, Ib)));
  } else {
    const Eigen::Vector3d mg = -body.mass * gravity;  // m (0 - g)
    F = castVector<S>(mg);
    M = cross(c, F);
  }
}

}  // namespace detail

/// Generalized joint forces (size nq, Model::jointNames() order, URDF sign convention) of the
/// motion in `data` with the world forces `forces` (3 x k, column k = force on the robot at
/// `points[k]`) applied as external forces, gravity `gravity_override` if given, else model.gravity(). `terms` selects what enters (see
/// TorqueTerms; All and Inertial need forwardKinematics with velocities and accelerations). Forces
/// on the root body do not change the torques; they enter `root_residual` (if not null), which
/// receives d_f - sum_k [f_k; p_k x f_k], the free-flyer rows. tau must have size nq (NumericError
/// otherwise), forces 3 x points.size(); both of the Data's scalar. No allocation.
template <class Scalar, class DF, class DT>
void jointTorques(const Model& model, const FixedRoot& root, Data<Scalar>& data, const std::vector<LinkPoint>& points,
                  const Eigen::MatrixBase<DF>& forces, const Eigen::MatrixBase<DT>& tau_out,
                  std::type_identity_t<Vector6<Scalar>>* root_residual = nullptr, TorqueTerms terms = TorqueTerms::All,
                  const std::optional<Eigen::Vector3d>& gravity_override = std::nullopt) {
  using namespace detail;
  const Eigen::Vector3d gravity = gravity_override.value_or(model.gravity());
  auto& tau = const_cast<Eigen::MatrixBase<DT>&>(tau_out).derived();
  if (tau.size() != model.nq())
    throw NumericError("jointTorques: expected tau of size nq = " + std::to_string(model.nq()) + ", got " +
                       std::to_string(tau.size()));
  if (forces.rows() != 3 || forces.cols() != static_cast<Eigen::Index>(points.size()))
    throw NumericError("jointTorques: expected forces of size 3 x " + std::to_string(points.size()) + ", got " +
                       std::to_string(forces.rows()) + " x " + std::to_string(forces.cols()));
  checkSizes(model, root, data.nbodies, tau.size(), "jointTorques");
  const auto& bodies = model.bodies();
  const bool inertial = terms != TorqueTerms::Static;
  const bool with_gravity = terms != TorqueTerms::Inertial;
  const bool with_contacts = terms != TorqueTerms::Inertial;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (hasInertia(bodies[b]))
      bodyWrench(bodies[b], data, b, gravity, inertial, with_gravity, data.subtree_force[b], data.subtree_moment[b]);
    else
      data.subtree_force[b] = data.subtree_moment[b] = zeroVector<Scalar>();
  }
  if (with_contacts)
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (points[k].link >= model.nlinks()) throw NumericError("jointTorques: point link index out of range");
      const std::size_t b = model.links()[points[k].link].body;
      const Vector3<Scalar> f(forces(0, k), forces(1, k), forces(2, k));
      const Vector3<Scalar> p = pointPosition(model, data, points[k]);
      data.subtree_force[b] -= f;
      data.subtree_moment[b] -= cross(p, f);
    }
  for (Eigen::Index i = 0; i < tau.size(); ++i) tau(i) = Scalar(0.0);
  const auto& steps = root.steps();
  for (std::size_t n = steps.size(); n-- > 0;) {
    const TraversalStep& st = steps[n];
    const Vector3<Scalar>& F = data.subtree_force[st.body];
    const Vector3<Scalar>& M = data.subtree_moment[st.body];
    const Vector3<Scalar>& s = data.axis[st.body];
    Scalar component;
    if (st.prismatic) {
      component = s[0] * F[0] + s[1] * F[1] + s[2] * F[2];
    } else {
      const Vector3<Scalar> Mo = M - cross(data.joint_point[st.body], F);  // moment about the joint point
      component = s[0] * Mo[0] + s[1] * Mo[1] + s[2] * Mo[2];
    }
    tau(st.coordinate) += component * st.scale;
    data.subtree_force[st.parent] += F;
    data.subtree_moment[st.parent] += M;
  }
  if (root_residual) {
    const std::size_t rb = root.rootBody();
    (*root_residual) << data.subtree_force[rb], data.subtree_moment[rb];
  }
}

}  // namespace contacto
