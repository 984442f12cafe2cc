#pragma once
/// \file
/// Gram matrices of B-spline bases: exact integrals of products of basis functions (or of their
/// derivatives), so that quadratic functionals of splines are exact quadratic forms in the control
/// points. With S(t) = sum_i N_i(t) P_i (d x n control points P):
///
///   integral_{t0}^{t1} |S^{(r)}(t)|^2 dt = trace(P G_r P^T),     G_r = derivativeGramMatrix(S, r),
///   integral S^{(r)} . R^{(r)} dt         = trace(P C_r Q^T),     C_r = crossGramMatrix(S, R, r),
///
/// for R(t) = sum_k M_k(t) Q_k another spline on the same [t0, t1] (knots may differ). Used by the
/// trajectory costs (integral of |q'''|^2, integral of |q - q_ref|^2). Products of polynomial pieces
/// are integrated by Gauss–Legendre on each piece of the union of breakpoints with enough nodes to
/// be exact (rounding only).
#include <Eigen/Core>

#include "contacto/spline/bspline.hpp"

namespace contacto {

/// G(i, j) = integral N_i^{(r)} N_j^{(r)} dt over [t0, t1] for the basis of `spline` (its degree
/// and knots; the control points are not used): n x n, symmetric positive semi-definite, zero
/// outside the band |i - j| <= degree. 0 <= r; r > degree gives the zero matrix. InputError for r < 0.
Eigen::MatrixXd derivativeGramMatrix(const BSpline& spline, int derivative);

/// C(i, k) = integral N_i^{(r)} M_k^{(r)} dt between the bases of `a` (n_a functions) and `b`
/// (n_b): n_a x n_b. Both must span the same [t0, t1] (InputError otherwise, or for r < 0).
Eigen::MatrixXd crossGramMatrix(const BSpline& a, const BSpline& b, int derivative);

}  // namespace contacto
