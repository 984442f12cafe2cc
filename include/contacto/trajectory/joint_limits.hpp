#pragma once
/// \file
/// Joint position and velocity limits on one interval as exact polynomials in sigma (TRAJECTORY.md,
/// constraint table): q is one polynomial per knot span, so these constraints carry no Taylor
/// error and their interval minimum is exact.
///
/// On the interval, q_c(sigma) = sum_j a_j sigma^j with a_j = sum_k B(j, k) P_{first+k, c}
/// (SpanBasis), so with normalized time s = t / T:
///
///   position:  q_c - q_min >= 0,        q_max - q_c >= 0          (affine in P_c)
///   velocity:  v_max T - Q_s,c >= 0,    v_max T + Q_s,c >= 0      (affine in P_c and T; T > 0)
///
/// Q_s has the coefficients (j + 1) a_{j+1}. Each polynomial is returned with its Jacobian:
/// rows = coefficients, columns = the p + 1 control points of joint c (local columns k * nq + c),
/// plus the column of T for the velocity limits.
#include <Eigen/Core>

#include "contacto/spline/bspline.hpp"
#include "contacto/trajectory/interval_derivatives.hpp"

namespace contacto {

/// One limit polynomial g(sigma) = sum_j g_j sigma^j on an interval, affine in the local variables.
struct LimitPolynomial {
  Eigen::VectorXd coefficients;  ///< g_j, j = 0..degree
  Eigen::MatrixXd jacobian;      ///< d g_j / d P_{first+k, joint}: (degree + 1) x (p + 1)
  Eigen::VectorXd duration_jacobian;  ///< d g_j / d T (zero for position limits)
};

/// q_c(sigma) - lower and upper - q_c(sigma) (degree p). Infinite bounds give infinite constants
/// (a continuous joint: no constraint; callers skip them).
void positionLimitPolynomials(const SpanBasis& basis, const BSpline& q, int joint, double lower, double upper,
                              LimitPolynomial& above_lower, LimitPolynomial& below_upper);

/// v_max T - Q_s,c(sigma) and v_max T + Q_s,c(sigma) (degree p - 1; v_max > 0 finite).
void velocityLimitPolynomials(const SpanBasis& basis, const BSpline& q, int joint, double velocity_limit,
                              double duration, LimitPolynomial& below_max, LimitPolynomial& above_min);

}  // namespace contacto
