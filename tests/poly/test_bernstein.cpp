// Bernstein form: reproduces the polynomial (evaluated here from the definition), end coefficients
// equal end values, min coefficient bounds the (dense-sampled) minimum from below.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/poly/bernstein.hpp"
#include "contacto/poly/polynomial.hpp"

namespace cp = contacto::poly;

namespace {
double binom(int n, int k) { return std::tgamma(n + 1.0) / (std::tgamma(k + 1.0) * std::tgamma(n - k + 1.0)); }
double bernsteinForm(const std::vector<double>& beta, double a, double b, double t) {
  const int n = static_cast<int>(beta.size()) - 1;
  const double u = (t - a) / (b - a);
  double s = 0.0;
  for (int k = 0; k <= n; ++k) s += beta[k] * binom(n, k) * std::pow(u, k) * std::pow(1 - u, n - k);
  return s;
}
double powerSum(const std::vector<double>& c, double t) {
  double s = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) s += c[i] * std::pow(t, static_cast<double>(i));
  return s;
}
}  // namespace

TEST(Bernstein, ReproducesThePolynomialAndBoundsItsMinimum) {
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(-1.0, 1.0), W(0.05, 2.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = trial % 9;
    std::vector<double> c(n + 1), beta(n + 1);
    for (auto& v : c) v = N(rng);
    const double a = U(rng), b = a + W(rng);
    cp::bernsteinCoefficients(c, a, b, beta);
    double scale = 0.0;
    for (int j = 0; j <= n; ++j) scale += std::abs(c[j]) * std::pow(std::max(std::abs(a), std::abs(b)), j);
    const double tol = 1e-12 * scale * (1 << std::min(n, 8));
    EXPECT_NEAR(beta.front(), powerSum(c, a), tol);
    EXPECT_NEAR(beta.back(), powerSum(c, b), tol);
    double sampled = std::numeric_limits<double>::infinity();
    for (int s = 0; s <= 2000; ++s) {
      const double t = a + (b - a) * s / 2000.0;
      const double v = powerSum(c, t);
      sampled = std::min(sampled, v);
      if (s % 200 == 0) {
        EXPECT_NEAR(bernsteinForm(beta, a, b, t), v, tol);
      }
    }
    EXPECT_LE(*std::min_element(beta.begin(), beta.end()), sampled + tol);
    // The precomputed linear map gives the same coefficients.
    const Eigen::MatrixXd M = cp::powerToBernsteinMatrix(n, a, b);
    const Eigen::VectorXd bm = M * Eigen::Map<const Eigen::VectorXd>(c.data(), n + 1);
    for (int k = 0; k <= n; ++k) EXPECT_NEAR(bm[k], beta[k], tol);
  }
}

TEST(Bernstein, BadInputThrows) {
  std::vector<double> c{1.0, 2.0}, out(2);
  EXPECT_THROW(cp::bernsteinCoefficients(c, 1.0, 1.0, out), contacto::NumericError);
  EXPECT_THROW(cp::bernsteinCoefficients(std::vector<double>{std::nan(""), 1.0}, 0.0, 1.0, out),
               contacto::NumericError);
  EXPECT_THROW(cp::powerToBernsteinMatrix(3, 0.0, -1.0), contacto::NumericError);
}
