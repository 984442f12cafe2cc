// Interval minimum and critical points against dense sampling and constructed critical points.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/poly/interval_minimum.hpp"
#include "contacto/poly/polynomial.hpp"
#include "testing/allocation_counter.hpp"

namespace cp = contacto::poly;

namespace {

// Direct power sum with incrementally formed powers (independent of Horner).
double powerSum(const std::vector<double>& c, double t) {
  double s = 0.0, power = 1.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    s += c[i] * power;
    power *= t;
  }
  return s;
}

// Antiderivative (zero constant term) of prod (t - r_i): a polynomial whose critical points are the r_i.
std::vector<double> withCriticalPoints(const std::vector<double>& rs, double c0 = 0.0) {
  std::vector<double> d{1.0};
  for (double r : rs) {
    std::vector<double> n(d.size() + 1, 0.0);
    for (std::size_t i = 0; i < d.size(); ++i) {
      n[i] -= r * d[i];
      n[i + 1] += d[i];
    }
    d = n;
  }
  std::vector<double> c(d.size() + 1);
  c[0] = c0;
  for (std::size_t i = 0; i < d.size(); ++i) c[i + 1] = d[i] / static_cast<double>(i + 1);
  return c;
}

}  // namespace

TEST(CriticalPoints, ConstructedCriticalPointsIncludingOnesAtTheEnds) {
  std::vector<double> out(8);
  // p' = (t + 0.5)(t - 0.1)(t - 0.7): all three inside [-1, 1].
  auto c = withCriticalPoints({-0.5, 0.1, 0.7});
  int k = cp::criticalPoints(c, -1.0, 1.0, out);
  ASSERT_EQ(k, 3);
  EXPECT_NEAR(out[0], -0.5, 1e-14);
  EXPECT_NEAR(out[1], 0.1, 1e-14);
  EXPECT_NEAR(out[2], 0.7, 1e-14);
  // Same polynomial on [-0.5, 0.7]: the critical points sit exactly on the ends and are kept.
  k = cp::criticalPoints(c, -0.5, 0.7, out);
  ASSERT_EQ(k, 3);
  EXPECT_NEAR(out[0], -0.5, 1e-14);
  EXPECT_NEAR(out[2], 0.7, 1e-14);
  EXPECT_GE(out[0], -0.5);
  EXPECT_LE(out[2], 0.7);
  // Outside points are dropped.
  k = cp::criticalPoints(c, 0.0, 0.5, out);
  ASSERT_EQ(k, 1);
  EXPECT_NEAR(out[0], 0.1, 1e-14);
  // Double critical point (inflection with zero slope) and a typical tau interval [-h, h].
  c = withCriticalPoints({0.02, 0.02, -0.05, 0.3});
  k = cp::criticalPoints(c, -0.1, 0.1, out);
  // The simple one (-0.05) must be found; the double one is no extremum (p' keeps its sign) and
  // may or may not be reported, but nothing else may be.
  ASSERT_GE(k, 1);
  EXPECT_NEAR(out[0], -0.05, 1e-13);
  for (int i = 1; i < k; ++i) EXPECT_NEAR(out[i], 0.02, 1e-7);
  // Complex roots of p' (t^2 + 0.04 -> real part 0) only with RealAndComplexParts.
  std::vector<double> pc{0.0, 0.04 * 1.0, 0.0, 1.0 / 3.0};  // p' = 0.04 + t^2
  EXPECT_EQ(cp::criticalPoints(pc, -1.0, 1.0, out), 0);
  k = cp::criticalPoints(pc, -1.0, 1.0, out, cp::CriticalSet::RealAndComplexParts);
  ASSERT_EQ(k, 1);
  EXPECT_NEAR(out[0], 0.0, 1e-15);
  // Linear and constant polynomials have none.
  EXPECT_EQ(cp::criticalPoints(std::vector<double>{1.0, 2.0}, -1.0, 1.0, out), 0);
  EXPECT_EQ(cp::criticalPoints(std::vector<double>{1.0}, -1.0, 1.0, out), 0);
}

// 10,000 random polynomials of degree 2..6 on random intervals, against 20,001 samples.
// Tolerances: rounding tol = 1e-12 * sum |c_i| R^i (R = max(|a|, |b|)), the size of Horner's
// rounding error with margin. The sampled minimum can exceed the true minimum by at most the
// sampling error max|p''| dt^2 / 8 (dt = (b - a)/20000) at an interior minimum (the ends are samples).
TEST(IntervalMinimum, AgreesWithDenseSamplingOnRandomPolynomials) {
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(-1.0, 1.0), H(0.02, 1.0), E(-3.0, 3.0);
  constexpr int kSamples = 20001;
  double worstAbove = 0.0;
  for (int trial = 0; trial < 10000; ++trial) {
    const int n = 2 + trial % 5;
    std::vector<double> c(n + 1);
    // Mix scales: plain normal coefficients, and Taylor-like ones c_j ~ h^-j on [-h, h].
    const bool taylorLike = trial % 3 == 0;
    const double h = H(rng);
    for (int j = 0; j <= n; ++j) c[j] = N(rng) * (taylorLike ? std::pow(10.0, E(rng)) : 1.0);
    double a, b;
    if (taylorLike) {
      a = -h;
      b = h;
    } else {
      a = U(rng) * 2.0;
      b = a + H(rng) * 2.0;
    }
    const auto m = cp::intervalMinimum(c, a, b);
    ASSERT_GE(m.argmin, a);
    ASSERT_LE(m.argmin, b);
    EXPECT_EQ(m.value, cp::evaluate(c, m.argmin));
    const double R = std::max(std::abs(a), std::abs(b));
    double scale = 0.0, curvature = 0.0;
    for (int j = 0; j <= n; ++j) {
      scale += std::abs(c[j]) * std::pow(R, j);
      if (j >= 2) curvature += j * (j - 1) * std::abs(c[j]) * std::pow(R, j - 2);
    }
    double sampled = std::numeric_limits<double>::infinity();
    const double dt = (b - a) / (kSamples - 1);
    for (int s = 0; s < kSamples; ++s) sampled = std::min(sampled, powerSum(c, a + s * dt));
    const double tol = 1e-12 * scale;
    worstAbove = std::max(worstAbove, (m.value - sampled) / scale);
    std::ostringstream desc;
    desc.precision(17);
    desc << "trial " << trial << " on [" << a << ", " << b << "], c =";
    for (double v : c) desc << " " << v;
    EXPECT_LE(m.value, sampled + tol) << desc.str();
    EXPECT_GE(m.value, sampled - curvature * dt * dt / 8.0 - tol) << desc.str();
  }
  RecordProperty("worst_relative_excess_over_sampled", std::to_string(worstAbove));
}

TEST(IntervalMinimum, ConstructedMinimaAndEnds) {
  // p = (t - 0.3)^2 + 1 on [-1, 1]: interior minimum 1 at 0.3.
  auto m = cp::intervalMinimum(std::vector<double>{1.09, -0.6, 1.0}, -1.0, 1.0);
  EXPECT_NEAR(m.value, 1.0, 1e-15);
  EXPECT_NEAR(m.argmin, 0.3, 1e-15);
  // Monotone on the interval: minimum at an end.
  m = cp::intervalMinimum(std::vector<double>{1.09, -0.6, 1.0}, 0.5, 2.0);
  EXPECT_EQ(m.argmin, 0.5);
  m = cp::intervalMinimum(std::vector<double>{0.0, -1.0}, 0.0, 2.0);
  EXPECT_EQ(m.argmin, 2.0);
  EXPECT_EQ(m.value, -2.0);
  // Constant: value, at a.
  m = cp::intervalMinimum(std::vector<double>{4.0, 0.0, 0.0}, -1.0, 1.0);
  EXPECT_EQ(m.value, 4.0);
  // Two local minima of a quartic with critical points -0.6, 0.1, 0.5 (p' = t^3 + ...):
  // the global one is found, whichever it is.
  const auto c = withCriticalPoints({-0.6, 0.1, 0.5}, 0.2);
  m = cp::intervalMinimum(c, -1.0, 1.0);
  const double expected = std::min({powerSum(c, -1.0), powerSum(c, 1.0), powerSum(c, -0.6), powerSum(c, 0.5)});
  EXPECT_NEAR(m.value, expected, 1e-15);
}

TEST(IntervalMinimum, AllocatesNothing) {
  std::vector<double> c{0.3, -1.0, 2.0, 0.5, -4.0, 1.5};
  volatile double sink = 0.0;
  const std::size_t before = contacto::testing::allocationCount();
  for (int i = 0; i < 100; ++i) {
    c[0] = 0.01 * i;
    const auto m = cp::intervalMinimum(c, -0.1, 0.1);
    sink = sink + m.value;
  }
  EXPECT_EQ(contacto::testing::allocationCount(), before);
  // Degree 7 (companion fallback) as well.
  std::vector<double> c7{0.3, -1.0, 2.0, 0.5, -4.0, 1.5, 0.7, -0.2};
  const std::size_t before7 = contacto::testing::allocationCount();
  sink = sink + cp::intervalMinimum(c7, -1.0, 1.0).value;
  EXPECT_EQ(contacto::testing::allocationCount(), before7);
  // Roots (closed forms and the fixed-capacity companion matrix) and critical points.
  std::vector<cp::Root> roots(8);
  std::vector<double> crit(8);
  const std::size_t beforeRoots = contacto::testing::allocationCount();
  sink = sink + cp::roots(c7, roots) + cp::roots(c, roots);
  sink = sink + cp::criticalPoints(c7, -1.0, 1.0, crit, cp::CriticalSet::RealAndComplexParts);
  EXPECT_EQ(contacto::testing::allocationCount(), beforeRoots);
  // The counter does see heap allocations (operator new and Eigen's malloc).
  const std::size_t beforeHeap = contacto::testing::allocationCount();
  {
    std::vector<double> v(100);
    Eigen::VectorXd e(100);
    sink = sink + v[0] + static_cast<double>(e.size());
  }
  EXPECT_GE(contacto::testing::allocationCount(), beforeHeap + 2);
}

TEST(IntervalMinimum, BadInputThrowsWithMessage) {
  const std::vector<double> c{1.0, 2.0, 3.0};
  auto expectMessage = [](auto&& f, const std::string& part) {
    try {
      f();
      FAIL() << "expected NumericError containing '" << part << "'";
    } catch (const contacto::NumericError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expectMessage([&] { cp::intervalMinimum(c, 1.0, 0.0); }, "empty or reversed interval");
  expectMessage([&] { cp::intervalMinimum(c, 1.0, 1.0); }, "expected a < b");
  expectMessage([&] { cp::intervalMinimum(c, std::nan(""), 1.0); }, "non-finite end");
  expectMessage([&] { cp::intervalMinimum(c, 0.0, std::numeric_limits<double>::infinity()); }, "non-finite end");
  expectMessage([&] { cp::intervalMinimum(std::vector<double>{1.0, std::nan(""), 1.0}, 0.0, 1.0); },
                "poly::intervalMinimum: coefficient 1 is nan");
  expectMessage([&] { cp::intervalMinimum(std::vector<double>{-std::numeric_limits<double>::infinity()}, 0.0, 1.0); },
                "coefficient 0 is -inf");
  std::vector<double> out(1);
  expectMessage([&] { cp::criticalPoints(c, 2.0, -2.0, out); }, "poly::criticalPoints: empty or reversed");
}
