#include "contacto/poly/bernstein.hpp"

#include <array>
#include <cmath>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/poly/checks.hpp"
#include "contacto/poly/polynomial.hpp"

namespace contacto::poly {
namespace {

// Binomial coefficients C(n, k) for n <= kMaxDegree (exact in double).
double binomial(int n, int k) {
  double v = 1.0;
  for (int i = 1; i <= k; ++i) v = v * (n - k + i) / i;
  return v;
}

}  // namespace

void bernsteinCoefficients(std::span<const double> c, double a, double b, std::span<double> out) {
  requireCoefficients(c, "poly::bernsteinCoefficients");
  requireInterval(a, b, "poly::bernsteinCoefficients");
  const int n = static_cast<int>(c.size()) - 1;
  if (out.size() < c.size())
    throw NumericError("poly::bernsteinCoefficients: output holds " + std::to_string(out.size()) +
                       " entries, need " + std::to_string(c.size()));
  // q(u) = p(a + (b - a) u), then beta_k = sum_{i <= k} C(k, i) / C(n, i) q_i (u^i in the
  // Bernstein basis of degree n).
  std::array<double, kMaxDegree + 1> q;
  rescaleToUnit(c, a, b, std::span<double>(q.data(), c.size()));
  for (int k = 0; k <= n; ++k) {
    double s = 0.0;
    for (int i = 0; i <= k; ++i) s += binomial(k, i) / binomial(n, i) * q[i];
    out[k] = s;
  }
}

void powerToBernsteinMatrix(int degree, double a, double b, Eigen::Ref<Eigen::MatrixXd> M) {
  requireInterval(a, b, "poly::powerToBernsteinMatrix");
  if (degree < 0 || degree > kMaxDegree)
    throw NumericError("poly::powerToBernsteinMatrix: degree " + std::to_string(degree) + " outside [0, " +
                       std::to_string(kMaxDegree) + "]");
  const int n = degree;
  if (M.rows() != n + 1 || M.cols() != n + 1)
    throw NumericError("poly::powerToBernsteinMatrix: matrix is " + std::to_string(M.rows()) + " x " +
                       std::to_string(M.cols()) + ", expected " + std::to_string(n + 1) + " x " +
                       std::to_string(n + 1));
  // Column j is the image of the monomial t^j: beta = L S e_j with S the rescaling
  // S_ij = C(j, i) a^(j-i) w^i and L_ki = C(k, i) / C(n, i).
  const double w = b - a;
  std::array<double, kMaxDegree + 1> s;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) s[i] = (i <= j) ? binomial(j, i) * std::pow(a, j - i) * std::pow(w, i) : 0.0;
    for (int k = 0; k <= n; ++k) {
      double v = 0.0;
      for (int i = 0; i <= k; ++i) v += binomial(k, i) / binomial(n, i) * s[i];
      M(k, j) = v;
    }
  }
}

Eigen::MatrixXd powerToBernsteinMatrix(int degree, double a, double b) {
  Eigen::MatrixXd M(degree + 1 > 0 ? degree + 1 : 0, degree + 1 > 0 ? degree + 1 : 0);
  powerToBernsteinMatrix(degree, a, b, M);
  return M;
}

}  // namespace contacto::poly
