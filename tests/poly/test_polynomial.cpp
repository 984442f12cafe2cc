// Horner, derivative, shift and rescaling against direct power sums and central differences.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/poly/polynomial.hpp"

namespace cp = contacto::poly;

namespace {
double powerSum(const std::vector<double>& c, double t) {
  double s = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) s += c[i] * std::pow(t, static_cast<double>(i));
  return s;
}
std::vector<double> randomPoly(std::mt19937& rng, int degree) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<double> c(degree + 1);
  for (auto& v : c) v = N(rng);
  return c;
}
}  // namespace

TEST(Polynomial, HornerMatchesPowerSumAndDerivativeMatchesCentralDifference) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    const auto c = randomPoly(rng, trial % 9);
    const double t = U(rng);
    EXPECT_NEAR(cp::evaluate(c, t), powerSum(c, t), 1e-12 * (1 + std::abs(powerSum(c, t))));
    const auto vd = cp::evaluateWithDerivative(c, t);
    EXPECT_DOUBLE_EQ(vd.value, cp::evaluate(c, t));
    const double h = 1e-5;
    const double fd = (powerSum(c, t + h) - powerSum(c, t - h)) / (2 * h);
    EXPECT_NEAR(vd.derivative, fd, 1e-6 * (1 + std::abs(fd)));
    std::vector<double> d(c.size());
    const std::size_t nd = cp::derivative(c, d);
    ASSERT_EQ(nd, c.size() - 1);
    d.resize(nd);
    EXPECT_NEAR(cp::evaluate(d, t), fd, 1e-6 * (1 + std::abs(fd)));
  }
  EXPECT_EQ(cp::evaluate(std::vector<double>{}, 3.0), 0.0);
}

TEST(Polynomial, ShiftScaleAndRescaleAreChangesOfVariable) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  for (int trial = 0; trial < 200; ++trial) {
    const auto c = randomPoly(rng, trial % 8);
    const double s = U(rng), t = U(rng), a = U(rng), b = a + 0.1 + std::abs(U(rng));
    std::vector<double> q(c.size());
    const double tol = 1e-11 * (1 + std::abs(powerSum(c, t + s)));
    cp::shift(c, s, q);
    EXPECT_NEAR(cp::evaluate(q, t), powerSum(c, t + s), 1e-10 * (1 + std::abs(powerSum(c, t + s))));
    cp::scale(c, s, q);
    EXPECT_NEAR(cp::evaluate(q, t), powerSum(c, s * t), tol + 1e-11 * std::abs(powerSum(c, s * t)));
    const double u = 0.5 + 0.5 * t / 1.5;  // in [0, 1]
    cp::rescaleToUnit(c, a, b, q);
    EXPECT_NEAR(cp::evaluate(q, u), powerSum(c, a + (b - a) * u), 1e-10 * (1 + std::abs(powerSum(c, a + (b - a) * u))));
    cp::rescaleToSymmetric(c, a, b, q);
    const double v = t / 1.5;  // in [-1, 1]
    const double tv = 0.5 * (a + b) + 0.5 * (b - a) * v;
    EXPECT_NEAR(cp::evaluate(q, v), powerSum(c, tv), 1e-10 * (1 + std::abs(powerSum(c, tv))));
    // In place (out aliases c).
    std::vector<double> w = c;
    cp::shift(w, s, w);
    EXPECT_NEAR(cp::evaluate(w, t), powerSum(c, t + s), 1e-10 * (1 + std::abs(powerSum(c, t + s))));
  }
}
