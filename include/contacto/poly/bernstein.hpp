#pragma once
// Bernstein form on an interval: p(t) = sum_k beta_k C(n,k) u^k (1-u)^(n-k), u = (t-a)/(b-a).
// By the convex-hull property min_k beta_k <= min_[a,b] p, beta_0 = p(a), beta_n = p(b): the
// hull formulation of ref. [2] (Lengagne et al.) constrains every beta_k >= 0.
#include <span>

#include <Eigen/Core>

namespace contacto::poly {

/// Bernstein coefficients of sum c[i] t^i on [a, b] (n = c.size() - 1). out.size() >= c.size().
/// Throws NumericError on NaN/Inf coefficients or a bad interval.
void bernsteinCoefficients(std::span<const double> c, double a, double b, std::span<double> out);

/// The linear map power -> Bernstein on [a, b] as an (n+1) x (n+1) matrix M (beta = M c), written
/// into M (resized by the caller to (n+1) x (n+1)). M depends only on n, a and the width b - a:
/// precompute it once per interval shape. Throws NumericError on a bad interval.
void powerToBernsteinMatrix(int degree, double a, double b, Eigen::Ref<Eigen::MatrixXd> M);

/// Convenience overload returning the matrix (allocates: setup code only).
Eigen::MatrixXd powerToBernsteinMatrix(int degree, double a, double b);

}  // namespace contacto::poly
