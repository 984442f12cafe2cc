#pragma once
/// \file
/// The contact forces of a trajectory on one interval with their Jacobians (paper eq. (11) with the
/// motion as a variable): f = Y d_f(q, q', q'', T) + Z(q) f~, f~ a B-spline in normalized time.
/// Per point, the world force f and the surface-frame force u = (t1.f, t2.f, n.f) as order-K jets
/// in sigma (truncated products, as the forces layer), each with its Jacobian w.r.t. the local
/// joint control points (the IntervalDerivatives columns k * nq + c), the local f~ control points
/// (columns kk * D + d, D = 3k - 6, kk = 0..p_f) and the duration T.
///
///   moving point j:  f_j = f~ tail (world frame),   u_j = A_j(q)^T f_j,  A_j = R_link(q) axes
///   root point r:    f_r = Yf_r (d_f - sum_j [f_j; p_j x f_j]) + N_r f~_2,  u_r = A_r^T f_r (A_r fixed)
///
/// d u_j / d q_c = A_j^T (f_j x w_c) with w_c the link's angular Jacobian column (the axes of the
/// steps on its path driven by q_c), contracted with the basis polynomials like every per-instant
/// partial; d (p_j x f_j) / dx = (dp_j/dx) x f_j.
///
/// The torques' contact part depends on the moving forces only (root-body forces never enter a
/// subtree): torque_f = d tau / d C_f = -J_j^T d f_j / d C_f.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/contact/contact_set.hpp"
#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/core/error.hpp"
#include "contacto/model/model.hpp"
#include "contacto/spline/bspline.hpp"
#include "contacto/trajectory/interval_derivatives.hpp"

namespace contacto {

/// Everything about the contacts that does not change with the motion (built once).
struct TrajectoryContacts {
  /// Points in parametrization order (root surface first), surface frames in the link frame,
  /// friction coefficients; the FED parametrization of the root points at `root_pose`.
  TrajectoryContacts(const Model& model, const ContactSet& contacts, const Eigen::Isometry3d& root_pose);

  std::vector<LinkPoint> points;
  std::vector<Eigen::Matrix3d> axes;  ///< per point: (t1, t2, n) in the link frame
  std::vector<double> mu;
  std::vector<int> surface;           ///< per point: index in the ContactSet
  int root_points = 0, moving_points = 0;
  int reduced_dimension = 0;           ///< D = 3k - 6
  FedParametrization fed;
  std::vector<Eigen::Matrix3d> root_frames;  ///< per root point: world rotation of its surface axes
};

template <int K>
struct IntervalForces {
  using JetK = Jet<K>;
  static constexpr int kRows = K + 1;

  IntervalForces(const TrajectoryContacts& contacts, int nq, int joint_degree, int force_degree);

  int nq = 0, q_columns = 0, f_columns = 0;  ///< (p + 1) nq and (p_f + 1) D
  SpanBasis force_basis;                    ///< f~'s span on the interval (rows 0..K)
  std::vector<Vector3<JetK>, Eigen::aligned_allocator<Vector3<JetK>>> world, local;  ///< per point
  /// per point, rows a * (K + 1) + m (component a of u, coefficient m)
  std::vector<Eigen::MatrixXd> local_q, local_f;  ///< 3 (K+1) x q_columns, 3 (K+1) x f_columns
  std::vector<Eigen::VectorXd> local_T;           ///< 3 (K+1)
  /// The same for the world forces (torques and the force cost use them).
  std::vector<Eigen::MatrixXd> world_q, world_f;
  std::vector<Eigen::VectorXd> world_T;
  /// d tau / d C_f (nq (K+1) x f_columns): torquesWithDerivatives gives the rest of tau's Jacobian.
  Eigen::MatrixXd torque_f;
  /// World force jets as a 3 x k matrix (the argument of torquesWithDerivatives).
  Eigen::Matrix<JetK, 3, Eigen::Dynamic> world_matrix;

  // workspace
  Eigen::MatrixXd force_block;                  ///< D x (p_f + 1)
  std::vector<JetK> ftilde;                    ///< D jets
  Vector6<JetK> residual;                      ///< d_f - sum_j A(p_j) f_j
  Eigen::MatrixXd residual_q, residual_f;      ///< 6 (K+1) x columns
  Eigen::VectorXd residual_T;
  Eigen::Matrix<JetK, 3, Eigen::Dynamic> angular;  ///< 3 x nq angular Jacobian of one link (jets)
  std::vector<char> seen;                          ///< nq flags
};

namespace detail {

/// Truncated product of the jet column v (rows row0 + m of J, column col) by the jet b.
template <int K>
Jet<K> columnJet(const Eigen::MatrixXd& J, Eigen::Index row0, Eigen::Index col) {
  Jet<K> r;
  for (int m = 0; m <= K; ++m) r[m] = J(row0 + m, col);
  return r;
}
template <int K>
void addColumnJet(Eigen::MatrixXd& J, Eigen::Index row0, Eigen::Index col, const Jet<K>& v, double scale = 1.0) {
  for (int m = 0; m <= K; ++m) J(row0 + m, col) += scale * v[m];
}

}  // namespace detail

template <int K>
IntervalForces<K>::IntervalForces(const TrajectoryContacts& c, int nq_, int joint_degree, int force_degree)
    : nq(nq_), q_columns((joint_degree + 1) * nq_), f_columns((force_degree + 1) * c.reduced_dimension) {
  const std::size_t k = c.points.size();
  const JetK zero(0.0);
  world.assign(k, Vector3<JetK>::Constant(zero));
  local = world;
  const Eigen::Index R3 = 3 * kRows;
  local_q.assign(k, Eigen::MatrixXd::Zero(R3, q_columns));
  local_f.assign(k, Eigen::MatrixXd::Zero(R3, f_columns));
  local_T.assign(k, Eigen::VectorXd::Zero(R3));
  world_q = local_q;
  world_f = local_f;
  world_T = local_T;
  torque_f = Eigen::MatrixXd::Zero(nq * kRows, f_columns);
  world_matrix = Eigen::Matrix<JetK, 3, Eigen::Dynamic>::Constant(3, static_cast<Eigen::Index>(k), zero);
  force_basis.coefficients = Eigen::MatrixXd::Zero(K + 1, force_degree + 1);
  force_block = Eigen::MatrixXd::Zero(c.reduced_dimension, force_degree + 1);
  ftilde.assign(static_cast<std::size_t>(c.reduced_dimension), zero);
  residual_q = Eigen::MatrixXd::Zero(6 * kRows, q_columns);
  residual_f = Eigen::MatrixXd::Zero(6 * kRows, f_columns);
  residual_T = Eigen::VectorXd::Zero(6 * kRows);
  angular = Eigen::Matrix<JetK, 3, Eigen::Dynamic>::Constant(3, nq, zero);
  seen.assign(static_cast<std::size_t>(nq), 0);
}

/// Forces of the interval [s_a, s_b] (normalized time) for the f~ spline `ftilde` (normalized
/// time, dimension D) and the kinematics `kin` (expandWithDerivatives on the same interval, built
/// with contacts.points). Fills values and Jacobians of `out`; call torquesWithDerivatives(model,
/// root, out.world_matrix, kin) after it for the torques. No allocation once `out` is built.
template <int K>
void forcesWithDerivatives(const Model& model, const FixedRoot& root, const TrajectoryContacts& c,
                           const BSpline& ftilde, double s_a, double s_b, const IntervalDerivatives<K>& kin,
                           IntervalForces<K>& out) {
  using J = Jet<K>;
  constexpr int R = K + 1;
  const int D = c.reduced_dimension, kf = c.root_points, kj = c.moving_points, n2 = 3 * kf - 6;
  const int pf = ftilde.degree(), nq = model.nq();
  if (ftilde.dimension() != D || (pf + 1) * D != out.f_columns || kin.local_columns != out.q_columns)
    throw NumericError("forcesWithDerivatives: f~ spline or kinematics do not match the workspace");
  if (kin.points.size() != c.points.size())
    throw NumericError("forcesWithDerivatives: the kinematics were built for another point list");
  // f~ on the interval: coefficients in sigma (rows 0..K of the span polynomial matrix).
  SpanBasis& Bf = out.force_basis;
  Bf.span = ftilde.spanOfInterval(s_a, s_b);
  Bf.first = ftilde.firstControlPoint(Bf.span);
  Bf.degree = pf;
  Bf.s_mid = 0.5 * (s_a + s_b);
  Bf.half_width = 0.5 * (s_b - s_a);
  if (std::abs(Bf.s_mid - kin.basis.s_mid) > 1e-12) throw NumericError("forcesWithDerivatives: interval mismatch");
  {
    Eigen::Matrix<double, BSpline::kMaxDegree + 1, BSpline::kMaxDegree + 1> Mbuf;
    auto M = Mbuf.topLeftCorner(pf + 1, pf + 1);
    ftilde.spanPolynomialMatrix(Bf.span, Bf.s_mid, M);
    Bf.coefficients.setZero();
    const int copy = std::min(pf + 1, K + 1);
    Bf.coefficients.topRows(copy) = M.topRows(copy);
  }
  out.force_block = ftilde.controlPoints().middleCols(Bf.first, pf + 1);
  auto basisJet = [&](int kk) {
    J b;
    for (int m = 0; m <= K; ++m) b[m] = Bf.coefficients(m, kk);
    return b;
  };
  for (int d = 0; d < D; ++d) {
    J v;
    for (int m = 0; m <= K; ++m) v[m] = Bf.coefficients.row(m).dot(out.force_block.row(d));
    out.ftilde[static_cast<std::size_t>(d)] = v;
  }
  for (auto* M : {&out.residual_q, &out.residual_f}) M->setZero();
  // Residual wrench r = d_f - sum_j [f_j; p_j x f_j] and its Jacobians (rows [F; M] x (K+1)).
  for (int i = 0; i < 6; ++i) out.residual[i] = kin.wrench[i];
  out.residual_q = kin.wrench_x;
  out.residual_T = kin.wrench_T;
  for (int j = 0; j < kj; ++j) {
    const std::size_t pj = static_cast<std::size_t>(kf + j);
    const Vector3<J>& p = kin.points[pj];
    const Vector3<J> f(out.ftilde[static_cast<std::size_t>(n2 + 3 * j)], out.ftilde[static_cast<std::size_t>(n2 + 3 * j + 1)],
                       out.ftilde[static_cast<std::size_t>(n2 + 3 * j + 2)]);
    const Vector3<J> pxf = detail::cross(p, f);
    for (int a = 0; a < 3; ++a) {
      out.residual[a] -= f[a];
      out.residual[3 + a] -= pxf[a];
    }
    // d/dC_q: -(dp/dx) x f on the columns where p moves.
    const Eigen::MatrixXd& Px = kin.points_x[pj];
    for (Eigen::Index col = 0; col < out.q_columns; ++col) {
      bool zero = true;
      for (Eigen::Index r = 0; r < Px.rows() && zero; ++r) zero = Px(r, col) == 0.0;
      if (zero) continue;
      const Vector3<J> dp(detail::columnJet<K>(Px, 0, col), detail::columnJet<K>(Px, R, col),
                          detail::columnJet<K>(Px, 2 * R, col));
      const Vector3<J> m = detail::cross(dp, f);
      for (int a = 0; a < 3; ++a) detail::addColumnJet<K>(out.residual_q, (3 + a) * R, col, m[a], -1.0);
    }
    // d/dC_f: -[e_a b_kk; p x e_a b_kk] for f_j's components.
    for (int kk = 0; kk <= pf; ++kk) {
      const J b = basisJet(kk);
      for (int a = 0; a < 3; ++a) {
        const Eigen::Index col = static_cast<Eigen::Index>(kk) * D + n2 + 3 * j + a;
        detail::addColumnJet<K>(out.residual_f, a * R, col, b, -1.0);
        Vector3<J> e(J(0.0), J(0.0), J(0.0));
        e[a] = b;
        const Vector3<J> m = detail::cross(p, e);
        for (int r = 0; r < 3; ++r) detail::addColumnJet<K>(out.residual_f, (3 + r) * R, col, m[r], -1.0);
      }
    }
  }
  const Eigen::MatrixXd& Yf = c.fed.rootParticular();  // 3 kf x 6
  const Eigen::MatrixXd& N = c.fed.rootNullBlock();    // 3 kf x n2
  // Root points: f_r = Yf_r r + N_r f~_2.
  for (int r = 0; r < kf; ++r) {
    const std::size_t ru = static_cast<std::size_t>(r);
    Eigen::MatrixXd& Wq = out.world_q[ru];
    Eigen::MatrixXd& Wf = out.world_f[ru];
    Eigen::VectorXd& WT = out.world_T[ru];
    Wq.setZero(), Wf.setZero(), WT.setZero();
    for (int a = 0; a < 3; ++a) {
      const int row = 3 * r + a;
      J v(0.0);
      for (int i = 0; i < 6; ++i) {
        const double y = Yf(row, i);
        if (y == 0.0) continue;
        v += out.residual[i] * y;
        Wq.middleRows(a * R, R) += y * out.residual_q.middleRows(i * R, R);
        Wf.middleRows(a * R, R) += y * out.residual_f.middleRows(i * R, R);
        WT.segment(a * R, R) += y * out.residual_T.segment(i * R, R);
      }
      for (int m2 = 0; m2 < n2; ++m2) {
        const double w = N(row, m2);
        if (w == 0.0) continue;
        v += out.ftilde[static_cast<std::size_t>(m2)] * w;
        for (int kk = 0; kk <= pf; ++kk)
          detail::addColumnJet<K>(Wf, a * R, static_cast<Eigen::Index>(kk) * D + m2, basisJet(kk), w);
      }
      out.world[ru][a] = v;
    }
    // u = A^T f, A constant.
    const Eigen::Matrix3d& A = c.root_frames[ru];
    Eigen::MatrixXd& Lq = out.local_q[ru];
    Eigen::MatrixXd& Lf = out.local_f[ru];
    Eigen::VectorXd& LT = out.local_T[ru];
    Lq.setZero(), Lf.setZero(), LT.setZero();
    for (int al = 0; al < 3; ++al) {
      J v(0.0);
      for (int i = 0; i < 3; ++i) {
        const double w = A(i, al);
        if (w == 0.0) continue;
        v += out.world[ru][i] * w;
        Lq.middleRows(al * R, R) += w * Wq.middleRows(i * R, R);
        Lf.middleRows(al * R, R) += w * Wf.middleRows(i * R, R);
        LT.segment(al * R, R) += w * WT.segment(i * R, R);
      }
      out.local[ru][al] = v;
    }
  }
  // Moving points: f_j = f~ tail, u_j = A_j(q)^T f_j.
  const DynamicsDerivatives<J>& dd = kin.partials;
  const auto& steps = root.steps();
  for (int j = 0; j < kj; ++j) {
    const std::size_t pj = static_cast<std::size_t>(kf + j);
    Eigen::MatrixXd& Wq = out.world_q[pj];
    Eigen::MatrixXd& Wf = out.world_f[pj];
    Eigen::VectorXd& WT = out.world_T[pj];
    Wq.setZero(), Wf.setZero(), WT.setZero();
    Vector3<J> f;
    for (int a = 0; a < 3; ++a) {
      f[a] = out.ftilde[static_cast<std::size_t>(n2 + 3 * j + a)];
      out.world[pj][a] = f[a];
      for (int kk = 0; kk <= pf; ++kk)
        detail::addColumnJet<K>(Wf, a * R, static_cast<Eigen::Index>(kk) * D + n2 + 3 * j + a, basisJet(kk));
    }
    // Surface axes in the world, as jets: A = R_link axes.
    const LinkInfo& link = model.links()[c.points[pj].link];
    const Matrix3<J>& Rb = kin.data.rotation[link.body];
    const Eigen::Matrix3d axesInBody = link.placement.linear() * c.axes[pj];
    Matrix3<J> A;
    for (int i = 0; i < 3; ++i)
      for (int al = 0; al < 3; ++al) A(i, al) = Rb(i, 0) * axesInBody(0, al) + Rb(i, 1) * axesInBody(1, al) + Rb(i, 2) * axesInBody(2, al);
    Eigen::MatrixXd& Lq = out.local_q[pj];
    Eigen::MatrixXd& Lf = out.local_f[pj];
    Eigen::VectorXd& LT = out.local_T[pj];
    Lq.setZero(), Lf.setZero(), LT.setZero();
    for (int al = 0; al < 3; ++al) {
      out.local[pj][al] = A(0, al) * f[0] + A(1, al) * f[1] + A(2, al) * f[2];
      for (int kk = 0; kk <= pf; ++kk) {
        const J b = basisJet(kk);
        for (int a = 0; a < 3; ++a)
          detail::addColumnJet<K>(Lf, al * R, static_cast<Eigen::Index>(kk) * D + n2 + 3 * j + a, A(a, al) * b);
      }
    }
    // d u / d q_c = A^T (f x w_c), w_c = sum of the path's step axes driven by q_c.
    const int step = dd.point_step[pj];
    if (step < 0) continue;
    for (int cc = 0; cc < nq; ++cc)
      for (int a = 0; a < 3; ++a) out.angular(a, cc) = J(0.0);
    for (int n : dd.path_steps[static_cast<std::size_t>(step)]) {
      const TraversalStep& st = steps[static_cast<std::size_t>(n)];
      for (int a = 0; a < 3; ++a) out.angular(a, st.coordinate) += dd.X[static_cast<std::size_t>(n)].w[a] * st.scale;
    }
    std::fill(out.seen.begin(), out.seen.end(), 0);
    for (int n : dd.path_steps[static_cast<std::size_t>(step)]) {
      const int cc = steps[static_cast<std::size_t>(n)].coordinate;
      if (out.seen[static_cast<std::size_t>(cc)]) continue;
      out.seen[static_cast<std::size_t>(cc)] = 1;
      const Vector3<J> w(out.angular(0, cc), out.angular(1, cc), out.angular(2, cc));
      const Vector3<J> fxw = detail::cross(f, w);
      for (int al = 0; al < 3; ++al) {
        const J du = A(0, al) * fxw[0] + A(1, al) * fxw[1] + A(2, al) * fxw[2];
        detail::contractPartials<K>(&du, nullptr, nullptr, kin.basis.coefficients, nq, cc, Lq, al * R);
      }
    }
  }
  for (std::size_t k = 0; k < c.points.size(); ++k)
    for (int a = 0; a < 3; ++a) out.world_matrix(a, static_cast<Eigen::Index>(k)) = out.world[k][a];
  // d tau / d C_f = -J_j^T d f_j / d C_f (moving points; J_j^T = point_q^T, jets).
  out.torque_f.setZero();
  for (int j = 0; j < kj; ++j) {
    const std::size_t pj = static_cast<std::size_t>(kf + j);
    if (dd.point_step[pj] < 0) continue;
    for (int i = 0; i < nq; ++i)
      for (int a = 0; a < 3; ++a) {
        const J& g = dd.point_q[pj](a, i);
        if (detail::isZeroJet(g)) continue;
        for (int kk = 0; kk <= pf; ++kk)
          detail::addColumnJet<K>(out.torque_f, i * R, static_cast<Eigen::Index>(kk) * D + n2 + 3 * j + a, g * basisJet(kk),
                                  -1.0);
      }
  }
}

}  // namespace contacto
