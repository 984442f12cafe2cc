#pragma once
// Taylor expansion on one interval (paper Sec. IV; docs/architecture.md "Time and intervals"): the
// order-K Taylor coefficients, in tau = t - t_mid, of the Newton–Euler wrench d_f(t) and of contact
// point positions p_k(t), for a joint trajectory that is one polynomial on the interval.
//
// The joint trajectory enters with order K + 2 (d_f needs q''). Instead of running forward
// kinematics on Jet<K+2> and differentiating the momentum twice, we feed jets of q, q' and q''
// (each truncated to order K: the coefficients of q'' up to tau^K involve those of q up to
// tau^(K+2)) to the same recursive velocity / acceleration pass as the double code. Truncated
// series arithmetic is exact up to its order, so the result equals the order-K Taylor polynomial
// of d_f(t) (tests check it against the momentum-rate route on Jet<K+2>), at the cost of jets of
// order K only.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/spline/bspline.hpp"
#include "contacto/taylor/jet.hpp"

namespace contacto {

/// Workspace for expansions of order K (a Data on jets; T = Interval for enclosures).
template <int K, class T = double>
using DataJet = Data<Jet<K, T>>;

/// Result of expandOnInterval: jets in tau = t - t_mid.
template <int K, class T = double>
struct IntervalExpansion {
  double t_mid = 0.0;       ///< expansion point t_mid = (t_a + t_b) / 2 (0 when given q_taylor directly)
  double half_width = 0.0;  ///< h = (t_b - t_a) / 2: tau ranges over [-h, h]
  /// d_f = [F; M_O] (6 jets of order K).
  Vector6<Jet<K, T>> wrench;
  /// World positions of the requested points, in the order given (3-vectors of jets).
  std::vector<Vector3<Jet<K, T>>, Eigen::aligned_allocator<Vector3<Jet<K, T>>>> points;
  /// Whole-body centre of mass (jets of order K).
  Vector3<Jet<K, T>> com;
};

/// The kinematic passes of an expansion once data.q, data.qd, data.qdd hold the jets of q, q'
/// and q'' (any coefficient type): positions, velocities, accelerations, then d_f, the CoM and
/// the points. Shared by expandOnInterval and by callers that build the joint jets themselves
/// (the certificate: interval enclosures of q's Taylor coefficients). No allocation once sized.
template <int K, class T>
void expandJointJets(const Model& model, const FixedRoot& root, DataJet<K, T>& data,
                     const std::vector<LinkPoint>& points, IntervalExpansion<K, T>& out) {
  detail::checkSizes(model, root, data.nbodies, static_cast<Eigen::Index>(data.q.size()), "expandJointJets");
  detail::forwardPositions(model, root, data, data.q);
  detail::forwardVelocities(root, data, data.qd);
  detail::forwardAccelerations(root, data, data.qd, data.qdd);
  out.wrench = newtonEulerWrench(model, data);
  out.com = centerOfMass(model, data);
  out.points.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (points[k].link >= model.nlinks()) throw NumericError("expandJointJets: point link index out of range");
    out.points[k] = pointPosition(model, data, points[k]);
  }
}

/// Order-K expansion of d_f and of `points` from the Taylor coefficients of q about t_mid:
/// q_taylor is nq x (K + 3), column j = coefficient of tau^j (q enters with order K + 2).
/// `out.points` is resized to points.size() (no allocation once sized). Throws NumericError on
/// size mismatches or non-finite coefficients.
template <int K, class Derived>
void expandOnInterval(const Model& model, const FixedRoot& root, DataJet<K>& data,
                      const Eigen::MatrixBase<Derived>& q_taylor, const std::vector<LinkPoint>& points,
                      IntervalExpansion<K>& out) {
  const int nq = model.nq();
  if (q_taylor.rows() != nq || q_taylor.cols() != K + 3)
    throw NumericError("expandOnInterval: expected q_taylor of size nq x (K+3) = " + std::to_string(nq) + " x " +
                       std::to_string(K + 3) + ", got " + std::to_string(q_taylor.rows()) + " x " +
                       std::to_string(q_taylor.cols()));
  detail::checkSizes(model, root, data.nbodies, nq, "expandOnInterval");
  for (int i = 0; i < nq; ++i) {
    Jet<K>& q = data.q[i];
    Jet<K>& qd = data.qd[i];
    Jet<K>& qdd = data.qdd[i];
    for (int j = 0; j <= K; ++j) {
      q[j] = q_taylor(i, j);
      qd[j] = (j + 1) * q_taylor(i, j + 1);
      qdd[j] = (j + 1) * (j + 2) * q_taylor(i, j + 2);
    }
    if (!std::isfinite(q[0] + qd[0] + qdd[0] + q_taylor.row(i).sum()))
      throw NumericError("expandOnInterval: non-finite Taylor coefficient for joint '" + model.jointNames()[i] + "'");
  }
  expandJointJets(model, root, data, points, out);
}

/// Order-K expansion on [t_a, t_b] of a joint trajectory given as a B-spline of dimension nq
/// (Model::jointNames() order). The interval must lie inside one knot span (NumericError
/// otherwise, from BSpline::spanOfInterval); the span's polynomial is re-centred at
/// t_mid = (t_a + t_b) / 2 and passed with order K + 2 (higher-degree terms cannot affect the
/// order-K coefficients of q, q', q''). No allocation once data's buffers are sized.
template <int K>
void expandOnInterval(const Model& model, const FixedRoot& root, DataJet<K>& data, const BSpline& q, double t_a,
                      double t_b, const std::vector<LinkPoint>& points, IntervalExpansion<K>& out) {
  if (q.dimension() != model.nq())
    throw NumericError("expandOnInterval: joint B-spline has dimension " + std::to_string(q.dimension()) +
                       ", expected nq = " + std::to_string(model.nq()));
  const int span = q.spanOfInterval(t_a, t_b);
  const double t_mid = 0.5 * (t_a + t_b);
  const int p = q.degree();
  data.polynomial_buffer.resize(model.nq(), p + 1);
  q.spanPolynomial(span, t_mid, data.polynomial_buffer);
  data.taylor_buffer.resize(model.nq(), K + 3);
  const int copy = std::min(p + 1, K + 3);
  data.taylor_buffer.leftCols(copy) = data.polynomial_buffer.leftCols(copy);
  data.taylor_buffer.rightCols(K + 3 - copy).setZero();
  expandOnInterval<K>(model, root, data, data.taylor_buffer, points, out);
  out.t_mid = t_mid;
  out.half_width = 0.5 * (t_b - t_a);
}

}  // namespace contacto
