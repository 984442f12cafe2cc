#pragma once
// Analytic partial derivatives, at one instant, of the Newton-Euler wrench d_f, the joint torques
// (joint_torques.hpp), the centre of mass and contact point positions with respect to the joint
// positions q, velocities q' and accelerations q'' (in the spirit of Carpentier & Mansard's RNEA
// derivatives, in world-frame spatial algebra at the origin, on any scalar: double or Jet<K>).
//
// Notation (Featherstone, world frame, all spatial vectors at the world origin): a motion is
// (w, v) with v the velocity of the body point at the origin, a force is (n, f) with n the moment
// about the origin; m x m', m x* f the spatial cross products; m . f = w.n + v.f. Each traversal
// step j (joint angle theta_j = scale q_c + bias) has the unit twist X_j = (s, o x s) (revolute,
// axis s through o) or (0, s) (prismatic); lambda(j) is the body before it. For body b the spatial
// inertia I_b, velocity V_b, acceleration A_b (no gravity), momentum h_b = I_b V_b and inertial
// wrench W_b = I_b A_b + V_b x* h_b (its sum over all bodies is the inertial part of d_f). A
// perturbation of theta_j moves the bodies beyond j rigidly with X_j, which gives, for b beyond j,
//
//   dV_b/dtheta_j  = X_j x (V_b - V_l),   dA_b/dtheta_j = X_j x (A_b - A_l) + Y_j x (V_b - V_l),
//   dV_b/dtheta'_j = X_j,                 dA_b/dtheta'_j = X_j x V_b + 2 Y_j,      dA_b/dtheta''_j = X_j,
//   dI_b/dtheta_j  = X_j x* I_b - I_b X_j x,                 with l = lambda(j), Y_j = V_l x X_j,
//
// and, summing over the subtree S_j (composites ^C: I^C, H^C = sum h_b, W^C, and the inertia rate
// Idot^C = sum (V_b x* I_b - I_b V_b x), itself a spatial inertia of zero mass):
//
//   dw_dq^C_j/dtheta_j   = X_j x* W^C_j + I^C_j u_j + Idot^C_j Y_j + Y_j x* H^C_j,  u_j = A_l x X_j - Y_j x V_l
//   dw_dq^C_j/dtheta'_j  = Idot^C_j X_j + X_j x* H^C_j + 2 I^C_j Y_j
//   dw_dq^C_j/dtheta''_j = I^C_j X_j
//
// which are the columns of d d_f. The torque of step i is tau_i = X_i . W^C_i; for j on the path
// to i (j = i included) X_i moves with W^C_i and the X_j x* W^C_i terms cancel:
//
//   dtau_i/dtheta_j = r_i . u_j + q_i . Y_j,   dtau_i/dtheta'_j = q_i . X_j + 2 r_i . Y_j,
//   dtau_i/dtheta''_j = r_i . X_j,             r_i = I^C_i X_i,  q_i = Idot^C_i X_i - X_i x* H^C_i,
//
// and for j beyond i, dtau_i/d(.)_j = X_i . dw_dq^C_j/d(.)_j. Gravity (the static part) and the contact
// forces (held fixed in the world) follow the same pattern; dtau/df_k is minus the velocity of the
// point p_k under X_i. Cost: O(bodies) composites plus O(1) jet operations per (joint, joint on its
// path) pair; tested against finite differences and forward-mode duals.
//
// Two phases: dynamicsDerivatives (kinematics only: composites, d_f and its derivatives, torque
// values without contacts, CoM, points) and torqueDerivatives (given the contact forces, which
// usually depend on d_f: the contact torques and the torque derivatives, combined as
// lambda * inertial + static - contact so that one matrix per derivative order is formed; lambda
// scales the inertial terms, 1 / T^2 in normalized time).
#include <cstddef>
#include <optional>
#include <string>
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

namespace spatial {

template <class S>
struct Motion {
  Vector3<S> w, v;  ///< angular velocity; velocity of the body point at the world origin
};
template <class S>
struct Force {
  Vector3<S> n, f;  ///< moment about the world origin; force
};
/// Spatial inertia (or a rate of one, mass 0) at the world origin: mass, first moment h = m c,
/// rotational inertia about the origin J.
template <class S>
struct Inertia {
  double m = 0.0;
  Vector3<S> h;
  Matrix3<S> J;
};

template <class S>
inline S dot3(const Vector3<S>& a, const Vector3<S>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class S>
inline Motion<S> cross(const Motion<S>& a, const Motion<S>& b) {
  return {detail::cross(a.w, b.w), Vector3<S>(detail::cross(a.w, b.v) + detail::cross(a.v, b.w))};
}
template <class S>
inline Force<S> crossForce(const Motion<S>& a, const Force<S>& f) {
  return {Vector3<S>(detail::cross(a.w, f.n) + detail::cross(a.v, f.f)), detail::cross(a.w, f.f)};
}
template <class S>
inline S dot(const Motion<S>& m, const Force<S>& f) {
  return dot3(m.w, f.n) + dot3(m.v, f.f);
}
/// Jets: the six truncated products summed coefficient by coefficient (no temporaries; this is the
/// inner loop of the torque derivatives).
template <int K>
inline Jet<K> dot(const Motion<Jet<K>>& m, const Force<Jet<K>>& f) {
  const Jet<K>* a[6] = {&m.w[0], &m.w[1], &m.w[2], &m.v[0], &m.v[1], &m.v[2]};
  const Jet<K>* b[6] = {&f.n[0], &f.n[1], &f.n[2], &f.f[0], &f.f[1], &f.f[2]};
  Jet<K> r;
  for (int k = 0; k <= K; ++k) {
    double s = 0.0;
    for (int e = 0; e < 6; ++e)
      for (int i = 0; i <= k; ++i) s += (*a[e])[i] * (*b[e])[k - i];
    r[k] = s;
  }
  return r;
}
template <class S>
inline Force<S> apply(const Inertia<S>& I, const Motion<S>& x) {
  const Vector3<S> Jw = detail::mul(I.J, x.w);
  return {Vector3<S>(Jw + detail::cross(I.h, x.v)),
          Vector3<S>(Vector3<S>(x.v[0] * I.m, x.v[1] * I.m, x.v[2] * I.m) - detail::cross(I.h, x.w))};
}
template <class S>
inline Force<S> operator+(const Force<S>& a, const Force<S>& b) {
  return {Vector3<S>(a.n + b.n), Vector3<S>(a.f + b.f)};
}
template <class S>
inline Force<S> operator-(const Force<S>& a, const Force<S>& b) {
  return {Vector3<S>(a.n - b.n), Vector3<S>(a.f - b.f)};
}
template <class S>
inline Motion<S> operator-(const Motion<S>& a, const Motion<S>& b) {
  return {Vector3<S>(a.w - b.w), Vector3<S>(a.v - b.v)};
}
template <class S>
inline Force<S> scaledForce(const Force<S>& a, double s) {
  return {Vector3<S>(a.n * s), Vector3<S>(a.f * s)};
}
template <class S>
inline void addTo(Inertia<S>& a, const Inertia<S>& b) {
  a.m += b.m;
  a.h += b.h;
  a.J += b.J;
}
template <class S>
inline Force<S> zeroForce() {
  return {detail::zeroVector<S>(), detail::zeroVector<S>()};
}
template <class S>
inline Inertia<S> zeroInertia() {
  Inertia<S> I;
  I.m = 0.0;
  I.h = detail::zeroVector<S>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) I.J(i, j) = S(0.0);
  return I;
}

}  // namespace spatial

/// Workspace and results of dynamicsDerivatives for one model, root and contact point list.
/// Built once (allocates); computing allocates nothing. All derivatives are with respect to the
/// independent coordinates (Model::jointNames()): a step's scale (-1 for joints traversed
/// backwards, the multiplier of mimic joints) is applied.
template <class Scalar>
struct DynamicsDerivatives {
  using MatrixS = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using VectorS = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  DynamicsDerivatives(const Model& model, const FixedRoot& root, const std::vector<LinkPoint>& points);

  // ---- values -----------------------------------------------------------------------------------
  /// d_f = wrench_inertial + wrench_static, [F; M_O]: inertial (no gravity) and static (-gravity
  /// wrench). dynamicsDerivatives.
  Vector6<Scalar> wrench_inertial, wrench_static;
  /// Joint torques tau = lambda torque_inertial + torque_static - torque_contact (jointTorques'
  /// convention for lambda = 1). Inertial and static: dynamicsDerivatives; contact: torqueDerivatives.
  VectorS torque_inertial, torque_static, torque_contact;

  // ---- partial derivatives (columns: coordinates) -----------------------------------------------
  /// d d_f_inertial / d(q, q', q'') (6 x nq each, rows [F; M_O]); d d_f_static / dq. dynamicsDerivatives.
  MatrixS wrench_inertial_q, wrench_inertial_qd, wrench_inertial_qdd, wrench_static_q;
  /// d tau / d(q, q', q'') of tau = lambda torque_inertial + torque_static - torque_contact, the
  /// world contact forces held fixed (nq x nq). torqueDerivatives.
  MatrixS torque_q, torque_qd, torque_qdd;
  /// d CoM / dq (3 x nq); d p_k / dq (3 x nq per point). d tau / d f_k = -point_q[k]^T
  /// (tau_contact = sum_k J_k(q)^T f_k).
  MatrixS com_q;
  std::vector<MatrixS> point_q;

  // ---- structure (fixed at construction) --------------------------------------------------------
  /// For each step: the steps on the path from the root to it, it included (root side first).
  std::vector<std::vector<int>> path_steps;
  /// For each point: the step reaching its body (-1 on the root body).
  std::vector<int> point_step;
  /// (i, j) coordinate pairs whose torque derivative can be nonzero (one on the other's path).
  std::vector<std::pair<int, int>> torque_pairs;
  std::vector<LinkPoint> points;

  // ---- workspace --------------------------------------------------------------------------------
  std::vector<spatial::Inertia<Scalar>> inertia, inertia_rate;  ///< per body, then composites
  std::vector<spatial::Force<Scalar>> momentum, wrench, static_wrench, contact_wrench;
  std::vector<Matrix3<Scalar>> contact_moment;  ///< sum over the subtree's points of p f^T
  std::vector<spatial::Motion<Scalar>> X, Y, u;
  std::vector<spatial::Force<Scalar>> dw_dq, dw_dqd, dw_dqdd, dw_static_dq, dw_contact_dq;  ///< per step: d(subtree composite)/d(own angle)
  std::vector<spatial::Force<Scalar>> r, qv;                    ///< per step: I^C X, Idot^C X - X x* H^C
  std::vector<spatial::Motion<Scalar>> uc;                      ///< per step: lambda u + a_g x X
  std::vector<spatial::Force<Scalar>> qc, rc, rd, cc, dw_combined_dq, dw_combined_dqd, dw_combined_dqdd;  ///< per step: combined pairing vectors
  std::vector<Vector3<Scalar>> point_world;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< of the last dynamicsDerivatives
};

namespace detail {

template <class S>
Matrix3<S> symmetricSandwich(const Matrix3<S>& R, const Eigen::Matrix3d& I) {
  // R I R^T (symmetric: 6 entries computed)
  const Matrix3<S> RI = mulConst(R, I);
  Matrix3<S> out;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      out(i, j) = RI(i, 0) * R(j, 0) + RI(i, 1) * R(j, 1) + RI(i, 2) * R(j, 2);
      if (j != i) out(j, i) = out(i, j);
    }
  return out;
}

}  // namespace detail

template <class Scalar>
DynamicsDerivatives<Scalar>::DynamicsDerivatives(const Model& model, const FixedRoot& root,
                                                 const std::vector<LinkPoint>& pts)
    : points(pts) {
  const int nq = model.nq();
  const std::size_t nb = model.nbodies(), ns = root.steps().size();
  if (root.nbodies() != nb) throw NumericError("DynamicsDerivatives: FixedRoot built for another model");
  const Scalar zero(0.0);
  auto zeroMatrix = [&](Eigen::Index r, Eigen::Index c) { return MatrixS::Constant(r, c, zero); };
  torque_inertial = torque_static = torque_contact = VectorS::Constant(nq, zero);
  wrench_inertial_q = wrench_inertial_qd = wrench_inertial_qdd = wrench_static_q = zeroMatrix(6, nq);
  torque_q = torque_qd = torque_qdd = zeroMatrix(nq, nq);
  com_q = zeroMatrix(3, nq);
  point_q.assign(pts.size(), zeroMatrix(3, nq));
  path_steps.resize(ns);
  const auto& steps = root.steps();
  for (std::size_t n = 0; n < ns; ++n) {
    const int parent_step = root.stepOfBody()[steps[n].parent];
    if (parent_step >= 0) path_steps[n] = path_steps[static_cast<std::size_t>(parent_step)];
    path_steps[n].push_back(static_cast<int>(n));
  }
  point_step.resize(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (pts[k].link >= model.nlinks()) throw NumericError("DynamicsDerivatives: point link index out of range");
    point_step[k] = root.stepOfBody()[model.links()[pts[k].link].body];
  }
  std::vector<char> related(static_cast<std::size_t>(nq) * nq, 0);
  for (std::size_t n = 0; n < ns; ++n)
    for (int m : path_steps[n]) {
      const int ci = steps[n].coordinate, cj = steps[static_cast<std::size_t>(m)].coordinate;
      related[static_cast<std::size_t>(ci) * nq + cj] = related[static_cast<std::size_t>(cj) * nq + ci] = 1;
    }
  for (int i = 0; i < nq; ++i)
    for (int j = 0; j < nq; ++j)
      if (related[static_cast<std::size_t>(i) * nq + j]) torque_pairs.emplace_back(i, j);
  inertia.assign(nb, spatial::zeroInertia<Scalar>());
  inertia_rate = inertia;
  momentum.assign(nb, spatial::zeroForce<Scalar>());
  wrench = static_wrench = contact_wrench = momentum;
  contact_moment.assign(nb, Matrix3<Scalar>::Constant(zero));
  const spatial::Motion<Scalar> zm{detail::zeroVector<Scalar>(), detail::zeroVector<Scalar>()};
  X.assign(ns, zm);
  Y = u = uc = X;
  dw_dq.assign(ns, spatial::zeroForce<Scalar>());
  dw_dqd = dw_dqdd = dw_static_dq = dw_contact_dq = r = qv = qc = rc = rd = cc = dw_combined_dq = dw_combined_dqd = dw_combined_dqdd = dw_dq;
  point_world.assign(pts.size(), detail::zeroVector<Scalar>());
}

/// Fills `out` (values and partial derivatives, see DynamicsDerivatives; everything but the
/// contact torques) for the state in `data` (forwardKinematics with velocities and accelerations,
/// or expandOnInterval), gravity `gravity_override` if given, else model.gravity(). No allocation.
template <class Scalar>
void dynamicsDerivatives(const Model& model, const FixedRoot& root, const Data<Scalar>& data,
                         DynamicsDerivatives<Scalar>& out,
                         const std::optional<Eigen::Vector3d>& gravity_override = std::nullopt) {
  const Eigen::Vector3d gravity = gravity_override.value_or(model.gravity());
  using namespace spatial;
  using detail::cross;
  using S = Scalar;
  const auto& bodies = model.bodies();
  const auto& steps = root.steps();
  const std::size_t nb = bodies.size(), ns = steps.size();
  const int nq = model.nq();
  if (out.inertia.size() != nb || out.X.size() != ns || out.torque_inertial.size() != nq)
    throw NumericError("dynamicsDerivatives: workspace built for another model or root");
  const S zero(0.0);
  out.gravity = gravity;
  const Motion<S> ag{detail::zeroVector<S>(), detail::castVector<S>(Eigen::Vector3d(-gravity))};

  // ---- per body: spatial inertia, its rate, momentum, inertial and static wrenches ---------------
  for (std::size_t b = 0; b < nb; ++b) {
    const Body& body = bodies[b];
    Inertia<S>& I = out.inertia[b];
    Inertia<S>& Id = out.inertia_rate[b];
    const Vector3<S>& c = data.com[b];
    const Matrix3<S> Ic = detail::symmetricSandwich(data.rotation[b], body.inertia);
    const Motion<S> V{data.angular_velocity[b], data.linear_velocity[b]};
    const Motion<S> A{data.angular_acceleration[b], data.linear_acceleration[b]};
    const double m = body.mass;
    I.m = m;
    I.h = Vector3<S>(c * m);
    const S cc = dot3(c, c);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) I.J(i, j) = Ic(i, j) - c[i] * c[j] * m;
    for (int i = 0; i < 3; ++i) I.J(i, i) += cc * m;
    // Rate of the inertia moving with V: h' = m c', J' = [w]x Ic - Ic [w]x (= WI + WI^T)
    // + m (2 c.c' 1 - c' c^T - c c'^T), c' the CoM velocity.
    const Vector3<S> vc = V.v + cross(V.w, c);
    Id.m = 0.0;
    Id.h = Vector3<S>(vc * m);
    Matrix3<S> WI;  // [w]x Ic
    for (int j = 0; j < 3; ++j) {
      const Vector3<S> col(Ic(0, j), Ic(1, j), Ic(2, j));
      const Vector3<S> wc = cross(V.w, col);
      WI(0, j) = wc[0], WI(1, j) = wc[1], WI(2, j) = wc[2];
    }
    const S cvc = dot3(c, vc) * (2.0 * m);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Id.J(i, j) = WI(i, j) + WI(j, i) - (vc[i] * c[j] + c[i] * vc[j]) * m;
    for (int i = 0; i < 3; ++i) Id.J(i, i) += cvc;
    out.momentum[b] = apply(I, V);
    out.wrench[b] = apply(I, A) + crossForce(V, out.momentum[b]);
    const Eigen::Vector3d mg = -m * gravity;
    out.static_wrench[b] = {cross(c, detail::castVector<S>(mg)), detail::castVector<S>(mg)};
  }

  // ---- backward pass: composites over subtrees, torque values, per-step derivative terms -------
  for (int c = 0; c < nq; ++c) out.torque_inertial[c] = out.torque_static[c] = zero;
  for (std::size_t n = ns; n-- > 0;) {
    const TraversalStep& st = steps[n];
    const std::size_t b = st.body, p = st.parent;
    const Vector3<S>& s = data.axis[b];
    Motion<S>& Xn = out.X[n];
    if (st.prismatic) {
      Xn.w = detail::zeroVector<S>();
      Xn.v = s;
    } else {
      Xn.w = s;
      Xn.v = cross(data.joint_point[b], s);
    }
    out.torque_inertial[st.coordinate] += dot(Xn, out.wrench[b]) * st.scale;
    out.torque_static[st.coordinate] += dot(Xn, out.static_wrench[b]) * st.scale;
    // The subtree composites of b are complete here (children come later in the traversal).
    const Inertia<S>& IC = out.inertia[b];
    const Inertia<S>& IdC = out.inertia_rate[b];
    const Force<S>& HC = out.momentum[b];
    const Motion<S> Vl{data.angular_velocity[p], data.linear_velocity[p]};
    const Motion<S> Al{data.angular_acceleration[p], data.linear_acceleration[p]};
    Motion<S>& Yn = out.Y[n];
    Yn = spatial::cross(Vl, Xn);
    out.u[n] = spatial::cross(Al, Xn) - spatial::cross(Yn, Vl);
    const Force<S> IY = apply(IC, Yn);
    out.r[n] = apply(IC, Xn);
    const Force<S> IdX = apply(IdC, Xn), XH = crossForce(Xn, HC);
    out.qv[n] = IdX - XH;
    out.dw_dq[n] = crossForce(Xn, out.wrench[b]) + apply(IC, out.u[n]) + apply(IdC, Yn) + crossForce(Yn, HC);
    out.dw_dqd[n] = IdX + XH + IY + IY;
    out.dw_dqdd[n] = out.r[n];
    // Static: d/dtheta of sum I_b a_g over the subtree, a_g = (0, -g): X x* W_s^C + I^C (a_g x X).
    out.dw_static_dq[n] = crossForce(Xn, out.static_wrench[b]) + apply(IC, spatial::cross(ag, Xn));
    addTo(out.inertia[p], IC);
    addTo(out.inertia_rate[p], IdC);
    out.momentum[p] = out.momentum[p] + HC;
    out.wrench[p] = out.wrench[p] + out.wrench[b];
    out.static_wrench[p] = out.static_wrench[p] + out.static_wrench[b];
  }
  const std::size_t rb = root.rootBody();
  out.wrench_inertial << out.wrench[rb].f, out.wrench[rb].n;
  out.wrench_static << out.static_wrench[rb].f, out.static_wrench[rb].n;

  // ---- d_f derivatives: each subtree composite's derivative with respect to its own step -------
  auto setZero = [&](typename DynamicsDerivatives<S>::MatrixS& M) {
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      for (Eigen::Index i = 0; i < M.rows(); ++i) M(i, j) = zero;
  };
  setZero(out.wrench_inertial_q), setZero(out.wrench_inertial_qd), setZero(out.wrench_inertial_qdd);
  setZero(out.wrench_static_q);
  auto addWrenchColumn = [](typename DynamicsDerivatives<S>::MatrixS& M, int c, const Force<S>& w, double scale) {
    for (int i = 0; i < 3; ++i) {
      M(i, c) += w.f[i] * scale;
      M(3 + i, c) += w.n[i] * scale;
    }
  };
  for (std::size_t n = 0; n < ns; ++n) {
    const int c = steps[n].coordinate;
    const double sc = steps[n].scale;
    addWrenchColumn(out.wrench_inertial_q, c, out.dw_dq[n], sc);
    addWrenchColumn(out.wrench_inertial_qd, c, out.dw_dqd[n], sc);
    addWrenchColumn(out.wrench_inertial_qdd, c, out.dw_dqdd[n], sc);
    addWrenchColumn(out.wrench_static_q, c, out.dw_static_dq[n], sc);
  }

  // ---- positions: CoM, points -------------------------------------------------------------------
  setZero(out.com_q);
  const double inv_mass = 1.0 / model.totalMass();
  for (std::size_t n = 0; n < ns; ++n) {
    const Inertia<S>& IC = out.inertia[steps[n].body];
    const Motion<S>& Xn = out.X[n];
    const Vector3<S> dc = Vector3<S>(cross(Xn.w, IC.h) + Xn.v * IC.m) * (inv_mass * steps[n].scale);
    for (int a = 0; a < 3; ++a) out.com_q(a, steps[n].coordinate) += dc[a];
  }
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    auto& Jp = out.point_q[k];
    setZero(Jp);
    const Vector3<S> p = pointPosition(model, data, out.points[k]);
    out.point_world[k] = p;
    if (out.point_step[k] < 0) continue;
    for (int n : out.path_steps[static_cast<std::size_t>(out.point_step[k])]) {
      const TraversalStep& st = steps[static_cast<std::size_t>(n)];
      const Motion<S>& Xn = out.X[static_cast<std::size_t>(n)];
      const Vector3<S> vp = Vector3<S>(cross(Xn.w, p) + Xn.v);  // velocity of p under X_n
      for (int a = 0; a < 3; ++a) Jp(a, st.coordinate) += vp[a] * st.scale;
    }
  }
}

/// The joint torques' contact part tau_contact = sum_k J_k(q)^T f_k (world forces: 3 x points,
/// column k on out.points[k]) and the derivatives of tau = lambda torque_inertial + torque_static -
/// torque_contact with respect to q, q', q'' at fixed world forces (out.torque_q, _qd, _qdd).
/// Needs dynamicsDerivatives on the same data first (composites, twists, point positions). No
/// allocation.
template <class Scalar, class DF>
void torqueDerivatives(const Model& model, const FixedRoot& root, const Eigen::MatrixBase<DF>& forces,
                       DynamicsDerivatives<Scalar>& out, double inertial_scale = 1.0) {
  using namespace spatial;
  using detail::cross;
  using S = Scalar;
  const auto& steps = root.steps();
  const std::size_t nb = model.nbodies(), ns = steps.size();
  if (out.inertia.size() != nb || out.X.size() != ns)
    throw NumericError("torqueDerivatives: workspace built for another model or root");
  if (forces.rows() != 3 || forces.cols() != static_cast<Eigen::Index>(out.points.size()))
    throw NumericError("torqueDerivatives: expected forces of size 3 x " + std::to_string(out.points.size()));
  const S zero(0.0);
  const double lambda = inertial_scale;
  for (std::size_t b = 0; b < nb; ++b) {
    out.contact_wrench[b] = zeroForce<S>();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out.contact_moment[b](i, j) = zero;
  }
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    const std::size_t b = model.links()[out.points[k].link].body;
    const Vector3<S> f(forces(0, k), forces(1, k), forces(2, k));
    const Vector3<S>& p = out.point_world[k];
    out.contact_wrench[b].n += cross(p, f);
    out.contact_wrench[b].f += f;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out.contact_moment[b](i, j) += p[i] * f[j];
  }
  const Motion<S> ag{detail::zeroVector<S>(), detail::castVector<S>(Eigen::Vector3d(-out.gravity))};
  for (Eigen::Index c = 0; c < out.torque_contact.size(); ++c) out.torque_contact[c] = zero;
  for (std::size_t n = ns; n-- > 0;) {
    const TraversalStep& st = steps[n];
    const std::size_t b = st.body, p = st.parent;
    const Motion<S>& Xn = out.X[n];
    out.torque_contact[st.coordinate] += dot(Xn, out.contact_wrench[b]) * st.scale;
    // As the subtree's points move with X (world forces fixed), its contact wrench changes by
    // E(X) = (P^C w - w tr P^C + v x F^C, 0), P^C = sum p f^T over the subtree's points; and
    // X_n . E(X) = ca . w + cb . v with ca = P^C^T w_n - w_n tr P^C, cb = F^C x w_n.
    const Matrix3<S>& P = out.contact_moment[b];
    const Vector3<S>& Fc = out.contact_wrench[b].f;
    const S trP = P(0, 0) + P(1, 1) + P(2, 2);
    out.dw_contact_dq[n].f = detail::zeroVector<S>();
    out.dw_contact_dq[n].n = Vector3<S>(detail::mul(P, Xn.w) - Xn.w * trP + cross(Xn.v, Fc));
    const Force<S> gc = crossForce(Xn, out.contact_wrench[b]);
    out.cc[n].n = Vector3<S>(detail::mulTransposed(P, Xn.w) - Xn.w * trP + gc.n);
    out.cc[n].f = Vector3<S>(cross(Fc, Xn.w) + gc.f);
    out.contact_wrench[p] = out.contact_wrench[p] + out.contact_wrench[b];
    out.contact_moment[p] += P;
    // Combined pairing vectors: lambda * inertial + static - contact.
    const Motion<S> agx = spatial::cross(ag, Xn);
    out.uc[n] = {Vector3<S>(out.u[n].w * lambda + agx.w), Vector3<S>(out.u[n].v * lambda + agx.v)};
    out.qc[n] = scaledForce(out.qv[n], lambda);
    out.rc[n] = scaledForce(out.r[n], lambda);
    out.rd[n] = scaledForce(out.r[n], 2.0 * lambda);
    out.dw_combined_dq[n] = scaledForce(out.dw_dq[n], lambda) + out.dw_static_dq[n] - out.dw_contact_dq[n];
    out.dw_combined_dqd[n] = scaledForce(out.dw_dqd[n], lambda);
    out.dw_combined_dqdd[n] = scaledForce(out.dw_dqdd[n], lambda);
  }
  for (const auto& [ci, cj] : out.torque_pairs) out.torque_q(ci, cj) = out.torque_qd(ci, cj) = out.torque_qdd(ci, cj) = zero;
  for (std::size_t i = 0; i < ns; ++i) {
    const int ci = steps[i].coordinate;
    const double si = steps[i].scale;
    const Force<S>& ri = out.r[i];
    for (int j : out.path_steps[i]) {
      const std::size_t ju = static_cast<std::size_t>(j);
      const int cj = steps[ju].coordinate;
      const double s = si * steps[ju].scale;
      const Motion<S>& Xj = out.X[ju];
      const Motion<S>& Yj = out.Y[ju];
      // tau_i's derivative in j's variables (j on the path to i, j == i included; the X_j x* W^C_i
      // terms cancel with dX_i): r_i . (lambda u_j + a_g x X_j) + lambda q_i . Y_j - X_j . c_i, etc.
      out.torque_q(ci, cj) += (dot(out.uc[ju], ri) + dot(Yj, out.qc[i]) - dot(Xj, out.cc[i])) * s;
      out.torque_qd(ci, cj) += (dot(Xj, out.qc[i]) + dot(Yj, out.rd[i])) * s;
      out.torque_qdd(ci, cj) += dot(Xj, out.rc[i]) * s;
      if (ju != i) {
        // tau_j's derivative in i's variables (i beyond j): X_j . d(subtree i composite) / d(.)_i.
        out.torque_q(cj, ci) += dot(Xj, out.dw_combined_dq[i]) * s;
        out.torque_qd(cj, ci) += dot(Xj, out.dw_combined_dqd[i]) * s;
        out.torque_qdd(cj, ci) += dot(Xj, out.dw_combined_dqdd[i]) * s;
      }
    }
  }
}

}  // namespace contacto
