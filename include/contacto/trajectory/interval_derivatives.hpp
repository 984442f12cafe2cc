#pragma once
/// \file
/// The interval expansion of a trajectory together with its exact derivatives with respect to the
/// joint B-spline control points of the span (TRAJECTORY.md, "Derivatives").
///
/// Time: the joint spline Q(s) lives in normalized time s = t / T in [0, 1]; an interval [s_a, s_b]
/// inside one knot span is expanded in sigma = s - s_mid (jets of order K). Every quantity is
/// computed with normalized-time derivatives Q_s, Q_ss, and the duration enters algebraically:
/// inertial terms are homogeneous of degree -2 in T (d_f = D_inertial / T^2 + D_static, and the
/// same for the torques), so the derivative with respect to T needs no kinematics at all.
///
/// Control points: on the interval q_c(sigma) = sum_k b_k(sigma) P_{first+k, c} with b_k the
/// span's basis polynomials, so for any output y(sigma) = F(q(sigma), q'(sigma), q''(sigma)),
/// computed pointwise in time,
///
///   dy / dP_{k,c} = (dy/dq_c) b_k + (dy/dq'_c) b_k' + (dy/dq''_c) b_k''      (truncated jet products)
///
/// with the per-instant partials from dynamicsDerivatives (analytic, on jets). Local columns are
/// ordered control point major: column k * nq + c is joint c of control point first + k, so the
/// interval's columns are the contiguous block starting at first * nq of a C_q layout
/// x[i * nq + c]. A Jacobian block of jets has rows output * (K + 1) + m (coefficient m).
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contacto/core/error.hpp"
#include "contacto/model/dynamics_derivatives.hpp"
#include "contacto/model/expansion.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/spline/bspline.hpp"
#include "contacto/taylor/jet.hpp"

namespace contacto {

/// One interval of the joint spline: its span, the local control points and the Taylor
/// coefficients in sigma of their basis polynomials.
struct SpanBasis {
  int span = 0;        ///< knot span of the interval
  int first = 0;       ///< first control point acting on it (span - degree)
  int degree = 0;      ///< p
  double s_mid = 0.0;   ///< expansion point (normalized time)
  double half_width = 0.0;
  /// rows j = 0..rows-1 (coefficient of sigma^j), columns k = 0..p: b_k(sigma) = sum_j B(j, k) sigma^j
  /// (zero rows beyond the degree).
  Eigen::MatrixXd coefficients;
};

/// Basis of the interval [s_a, s_b] (inside one span: NumericError otherwise), `rows` coefficients.
SpanBasis spanBasis(const BSpline& q, double s_a, double s_b, int rows);

/// Values (jets in sigma, normalized time) and their Jacobians with respect to the local control
/// points and the duration T, for one interval.
template <int K>
struct IntervalDerivatives {
  using JetK = Jet<K>;
  static constexpr int kRows = K + 1;

  IntervalDerivatives(const Model& model, const FixedRoot& root, const std::vector<LinkPoint>& points, int degree);

  int nq = 0, local_columns = 0;  ///< nq and (p + 1) nq
  double duration = 1.0;         ///< T of the last expansion
  SpanBasis basis;

  // ---- expandWithDerivatives ---------------------------------------------------------------------
  /// d_f = wrench_inertial / T^2 + wrench_static, [F; M_O], jets in sigma (the physical wrench at
  /// t = T (s_mid + sigma)).
  Vector6<JetK> wrench, wrench_inertial;
  Vector3<JetK> com;
  std::vector<Vector3<JetK>, Eigen::aligned_allocator<Vector3<JetK>>> points;
  /// Jacobians of the coefficients (rows output * (K + 1) + m): w.r.t. the local columns, and w.r.t. T.
  Eigen::MatrixXd wrench_x;             ///< 6 (K+1) x local_columns
  Eigen::VectorXd wrench_T;             ///< 6 (K+1): -2 wrench_inertial / T^3
  Eigen::MatrixXd com_x;                ///< 3 (K+1) x localColumns (no T dependence)
  std::vector<Eigen::MatrixXd> points_x;  ///< 3 (K+1) x local_columns each

  // ---- torquesWithDerivatives ----------------------------------------------------------------------
  /// tau = torque_inertial / T^2 + torque_static - sum_k J_k^T f_k (URDF convention), jets in sigma.
  Eigen::Matrix<JetK, Eigen::Dynamic, 1> torque;
  Eigen::MatrixXd torque_x;  ///< nq (K+1) x local_columns, at fixed world forces
  Eigen::VectorXd torque_T;  ///< nq (K+1)
  // d tau / d f_k = -partials.point_q[k]^T (jets): contract with the forces' own Jacobians.

  // workspace
  DataJet<K> data;
  DynamicsDerivatives<JetK> partials;
  IntervalExpansion<K> expansion;
  Eigen::MatrixXd control_block, taylor;  ///< nq x (p+1), nq x (K+3)
  Eigen::Matrix<JetK, 6, Eigen::Dynamic> wrench_partial_q;  ///< combined d d_f / dq (6 x nq)
};

namespace detail {

/// Adds to J (rows row0..row0+K, columns k * nq + c) the contraction of the per-instant partials
/// y_q, y_qd, y_qdd (any may be null) of one output with the basis polynomials:
/// J(m, k) = sum_j B(j, k) w(m, j), w(m, j) = y_q[m-j] + j y_qd[m-j+1] + j (j-1) y_qdd[m-j+2]
/// (w is the Jacobian of the output's coefficients w.r.t. the Taylor coefficients of q_c).
template <int K>
void contractPartials(const Jet<K>* y_q, const Jet<K>* y_qd, const Jet<K>* y_qdd, const Eigen::MatrixXd& B, int nq,
                      int c, Eigen::MatrixXd& J, Eigen::Index row0) {
  constexpr int R = K + 1, C = K + 3;
  const int p = static_cast<int>(B.cols()) - 1;
  const int jrows = std::min(static_cast<int>(B.rows()), p + 1);  // B's rows beyond the degree are zero
  double w[R][C] = {};
  int jmax[R];
  for (int m = 0; m < R; ++m) jmax[m] = -1;
  if (y_q)
    for (int m = 0; m < R; ++m) {
      for (int j = 0; j <= m; ++j) w[m][j] += (*y_q)[m - j];
      jmax[m] = m;
    }
  if (y_qd)
    for (int m = 0; m < R; ++m) {
      for (int j = 1; j <= m + 1; ++j) w[m][j] += j * (*y_qd)[m - j + 1];
      jmax[m] = m + 1;
    }
  if (y_qdd)
    for (int m = 0; m < R; ++m) {
      for (int j = 2; j <= m + 2; ++j) w[m][j] += j * (j - 1) * (*y_qdd)[m - j + 2];
      jmax[m] = m + 2;
    }
  for (int m = 0; m < R; ++m) jmax[m] = std::min(jmax[m], jrows - 1);
  for (int k = 0; k <= p; ++k) {
    double* col = J.data() + (static_cast<Eigen::Index>(k) * nq + c) * J.rows() + row0;
    const double* b = B.data() + static_cast<Eigen::Index>(k) * B.rows();
    for (int m = 0; m < R; ++m) {
      double acc = 0.0;
      for (int j = 0; j <= jmax[m]; ++j) acc += w[m][j] * b[j];
      col[m] += acc;
    }
  }
}

template <int K>
bool isZeroJet(const Jet<K>& x) {
  for (int j = 0; j <= K; ++j)
    if (x[j] != 0.0) return false;
  return true;
}

}  // namespace detail

template <int K>
IntervalDerivatives<K>::IntervalDerivatives(const Model& model, const FixedRoot& root,
                                            const std::vector<LinkPoint>& pts, int degree)
    : nq(model.nq()),
      local_columns((degree + 1) * model.nq()),
      data(model),
      partials(model, root, pts),
      control_block(model.nq(), degree + 1),
      taylor(model.nq(), K + 3),
      wrench_partial_q(6, model.nq()) {
  if (degree < 0 || degree > BSpline::kMaxDegree) throw InputError("IntervalDerivatives: bad spline degree");
  const JetK zero(0.0);
  points.assign(pts.size(), Vector3<JetK>::Constant(zero));
  torque = Eigen::Matrix<JetK, Eigen::Dynamic, 1>::Constant(nq, zero);
  wrench_x = Eigen::MatrixXd::Zero(6 * kRows, local_columns);
  wrench_T = Eigen::VectorXd::Zero(6 * kRows);
  com_x = Eigen::MatrixXd::Zero(3 * kRows, local_columns);
  points_x.assign(pts.size(), Eigen::MatrixXd::Zero(3 * kRows, local_columns));
  torque_x = Eigen::MatrixXd::Zero(nq * kRows, local_columns);
  torque_T = Eigen::VectorXd::Zero(nq * kRows);
  basis.coefficients = Eigen::MatrixXd::Zero(K + 3, degree + 1);
  expansion.points.resize(0);
}

/// Expands the joint spline `q` (normalized time s in [0, 1], dimension nq) on [s_a, s_b] for the
/// duration T and fills the wrench, CoM and points of `out` with their Jacobians. No allocation
/// once `out` is built. Gravity `gravity` if given, else model.gravity().
template <int K>
void expandWithDerivatives(const Model& model, const FixedRoot& root, const BSpline& q, double s_a, double s_b,
                           double duration, IntervalDerivatives<K>& out,
                           const std::optional<Eigen::Vector3d>& gravity = std::nullopt) {
  const int nq = model.nq();
  const int p = q.degree();
  if (q.dimension() != nq || (p + 1) * nq != out.local_columns)
    throw NumericError("expandWithDerivatives: spline dimension / degree do not match the workspace");
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw NumericError("expandWithDerivatives: duration T = " + std::to_string(duration) + ", expected finite > 0");
  out.duration = duration;
  const double lambda = 1.0 / (duration * duration);
  // Basis polynomials of the span in sigma, and the Taylor coefficients of q.
  SpanBasis& B = out.basis;
  B.span = q.spanOfInterval(s_a, s_b);
  B.first = q.firstControlPoint(B.span);
  B.degree = p;
  B.s_mid = 0.5 * (s_a + s_b);
  B.half_width = 0.5 * (s_b - s_a);
  const int copy = std::min(p + 1, K + 3);
  {
    Eigen::Matrix<double, BSpline::kMaxDegree + 1, BSpline::kMaxDegree + 1> Mbuf;
    auto M = Mbuf.topLeftCorner(p + 1, p + 1);
    q.spanPolynomialMatrix(B.span, B.s_mid, M);
    B.coefficients.setZero();
    B.coefficients.topRows(copy) = M.topRows(copy);
  }
  out.control_block = q.controlPoints().middleCols(B.first, p + 1);
  out.taylor.noalias() = out.control_block * B.coefficients.transpose();
  // Values: the model layer's expansion (jets of q, q', q'' in sigma), then the analytic partials.
  static const std::vector<LinkPoint> kNoPoints;
  expandOnInterval<K>(model, root, out.data, out.taylor, kNoPoints, out.expansion);
  DynamicsDerivatives<Jet<K>>& d = out.partials;
  dynamicsDerivatives(model, root, out.data, d, gravity);
  constexpr int R = K + 1;
  const double dlambda = -2.0 / (duration * duration * duration);
  for (int i = 0; i < 6; ++i) {
    out.wrench_inertial[i] = d.wrench_inertial[i];
    out.wrench[i] = d.wrench_inertial[i] * lambda + d.wrench_static[i];
    for (int m = 0; m <= K; ++m) out.wrench_T[i * R + m] = d.wrench_inertial[i][m] * dlambda;
    for (int c = 0; c < nq; ++c) out.wrench_partial_q(i, c) = d.wrench_inertial_q(i, c) * lambda + d.wrench_static_q(i, c);
  }
  out.com = out.expansion.com;
  for (std::size_t k = 0; k < out.points.size(); ++k) out.points[k] = d.point_world[k];

  // Contractions with the basis polynomials.
  const Eigen::MatrixXd& Bc = B.coefficients;
  out.wrench_x.setZero();
  out.com_x.setZero();
  for (int c = 0; c < nq; ++c) {
    for (int i = 0; i < 6; ++i) {
      const Jet<K> wd = d.wrench_inertial_qd(i, c) * lambda, wdd = d.wrench_inertial_qdd(i, c) * lambda;
      detail::contractPartials<K>(&out.wrench_partial_q(i, c), &wd, &wdd, Bc, nq, c, out.wrench_x, i * R);
    }
    for (int a = 0; a < 3; ++a)
      detail::contractPartials<K>(&d.com_q(a, c), nullptr, nullptr, Bc, nq, c, out.com_x, a * R);
  }
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    Eigen::MatrixXd& J = out.points_x[k];
    J.setZero();
    if (d.point_step[k] < 0) continue;  // on the root body: fixed
    for (int n : d.path_steps[static_cast<std::size_t>(d.point_step[k])]) {
      const int c = root.steps()[static_cast<std::size_t>(n)].coordinate;
      bool seen = false;  // a coordinate driving several steps of the path is contracted once
      for (int n2 : d.path_steps[static_cast<std::size_t>(d.point_step[k])]) {
        if (n2 == n) break;
        if (root.steps()[static_cast<std::size_t>(n2)].coordinate == c) seen = true;
      }
      if (seen) continue;
      for (int a = 0; a < 3; ++a)
        detail::contractPartials<K>(&d.point_q[k](a, c), nullptr, nullptr, Bc, nq, c, J, a * R);
    }
  }
}

/// Joint torques on the interval for the world force jets `forces` (3 x points, column k on the
/// k-th point of the workspace; jets in sigma) and their Jacobians w.r.t. the local control points
/// (at fixed forces) and T. d tau / d f_k = -out.partials.point_q[k]^T. Needs expandWithDerivatives
/// on the same interval first. No allocation.
template <int K, class DF>
void torquesWithDerivatives(const Model& model, const FixedRoot& root, const Eigen::MatrixBase<DF>& forces,
                            IntervalDerivatives<K>& out) {
  DynamicsDerivatives<Jet<K>>& d = out.partials;
  const double T = out.duration, lambda = 1.0 / (T * T), dlambda = -2.0 / (T * T * T);
  torqueDerivatives(model, root, forces, d, lambda);
  constexpr int R = K + 1;
  for (int i = 0; i < out.nq; ++i) {
    out.torque[i] = d.torque_inertial[i] * lambda + d.torque_static[i] - d.torque_contact[i];
    for (int m = 0; m <= K; ++m) out.torque_T[i * R + m] = d.torque_inertial[i][m] * dlambda;
  }
  out.torque_x.setZero();
  for (const auto& [i, c] : d.torque_pairs)
    detail::contractPartials<K>(&d.torque_q(i, c), &d.torque_qd(i, c), &d.torque_qdd(i, c), out.basis.coefficients,
                                out.nq, c, out.torque_x, i * R);
}

}  // namespace contacto
