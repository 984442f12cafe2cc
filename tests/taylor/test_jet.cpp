// Jet<K> arithmetic and elementary functions against independent references: closed-form
// Taylor coefficients, algebraic identities, finite differences of the double function, and the
// h^(K+1) decay of the truncation error measured on composed functions.
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/taylor/jet.hpp"

using contacto::Jet;

namespace {

constexpr double kPi = std::numbers::pi;

double factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

/// Generalized binomial coefficient binom(r, j) for real r.
double binom(double r, int j) {
  double b = 1.0;
  for (int i = 0; i < j; ++i) b *= (r - i) / (i + 1);
  return b;
}

template <int K>
void expectCoeffs(const Jet<K>& x, const std::array<double, K + 1>& expected, double tol, const char* what) {
  for (int j = 0; j <= K; ++j)
    EXPECT_NEAR(x[j], expected[j], tol * std::max(1.0, std::abs(expected[j]))) << what << " coefficient " << j;
}

template <int K, class F>
std::array<double, K + 1> coeffsOf(F f) {
  std::array<double, K + 1> c{};
  for (int j = 0; j <= K; ++j) c[j] = f(j);
  return c;
}

}  // namespace

TEST(Jet, ConstructionAccessAndHorner) {
  Jet<4> zero;
  for (int j = 0; j <= 4; ++j) EXPECT_EQ(zero[j], 0.0);
  Jet<4> c = 2.5;  // implicit from double
  EXPECT_EQ(c.value(), 2.5);
  EXPECT_EQ(c[1], 0.0);
  auto v = Jet<4>::variable(1.5, -2.0);
  EXPECT_EQ(v[0], 1.5);
  EXPECT_EQ(v[1], -2.0);
  EXPECT_EQ(v[2], 0.0);
  EXPECT_EQ(Jet<4>::order, 4);
  EXPECT_EQ(Jet<0>::variable(3.0).value(), 3.0);  // slope dropped at order 0

  Jet<4> p(std::array<double, 5>{1.0, -2.0, 0.5, 3.0, -1.0});
  for (double tau : {-1.3, -0.2, 0.0, 0.7, 2.0}) {
    const double direct = 1.0 - 2.0 * tau + 0.5 * tau * tau + 3.0 * std::pow(tau, 3) - std::pow(tau, 4);
    EXPECT_NEAR(p.eval(tau), direct, 1e-13 * std::max(1.0, std::abs(direct)));
  }
  p[2] = 7.0;
  EXPECT_EQ(p.coeffs()[2], 7.0);
}

TEST(Jet, ProductOfBinomialsGivesBinomialCoefficients) {
  // (2 + tau)^n expanded by repeated multiplication, by pow(x, int) and by pow(x, double).
  const auto x = Jet<7>::variable(2.0);
  Jet<7> prod = 1.0;
  for (int n = 1; n <= 6; ++n) {
    prod *= x;
    const auto expected = coeffsOf<7>([&](int j) { return binom(n, j) * std::pow(2.0, n - j); });
    expectCoeffs<7>(prod, expected, 1e-14, "product");
    expectCoeffs<7>(pow(x, n), expected, 1e-14, "pow int");
    expectCoeffs<7>(pow(x, static_cast<double>(n)), expected, 1e-13, "pow double");
  }
  expectCoeffs<7>(square(x), coeffsOf<7>([](int j) { return binom(2, j) * std::pow(2.0, 2 - j); }), 1e-15,
                  "square");
  // Negative integer power: (2 + tau)^-3 = sum binom(-3, j) 2^(-3-j) tau^j.
  expectCoeffs<7>(pow(x, -3), coeffsOf<7>([](int j) { return binom(-3, j) * std::pow(2.0, -3 - j); }), 1e-14,
                  "pow -3");
}

TEST(Jet, PolynomialProductAgreesWithPointwiseProductBelowTheOrder) {
  // deg p + deg q <= K: no truncation, so (p q)(tau) == p(tau) q(tau).
  Jet<6> p(std::array<double, 7>{0.3, -1.1, 2.0, 0.4, 0, 0, 0});
  Jet<6> q(std::array<double, 7>{-0.7, 0.2, 0.9, -1.5, 0, 0, 0});
  for (double tau = -1.0; tau <= 1.0; tau += 0.125) {
    EXPECT_NEAR((p * q).eval(tau), p.eval(tau) * q.eval(tau), 1e-13);
    EXPECT_NEAR((p + q).eval(tau), p.eval(tau) + q.eval(tau), 1e-14);
    EXPECT_NEAR((p - q).eval(tau), p.eval(tau) - q.eval(tau), 1e-14);
    EXPECT_NEAR((3.0 * p - q / 2.0 + 1.0).eval(tau), 3.0 * p.eval(tau) - q.eval(tau) / 2.0 + 1.0, 1e-13);
    EXPECT_NEAR((2.0 - p).eval(tau), 2.0 - p.eval(tau), 1e-14);
    EXPECT_NEAR((-p).eval(tau), -p.eval(tau), 1e-15);
  }
  // Division undoes multiplication.
  expectCoeffs<6>((p * q) / q, p.coeffs(), 1e-12, "(p q) / q");
  Jet<6> r = p;
  r *= q;
  r /= q;
  expectCoeffs<6>(r, p.coeffs(), 1e-12, "compound *= /=");
  r += q;
  r -= q;
  r += 2.0;
  r -= 2.0;
  r *= 4.0;
  r /= 4.0;
  expectCoeffs<6>(r, p.coeffs(), 1e-14, "compound with doubles");
  // Aliasing: x *= x and x /= x.
  Jet<6> a = p;
  a *= a;
  expectCoeffs<6>(a, (p * p).coeffs(), 1e-15, "x *= x");
  a /= a;
  expectCoeffs<6>(a, Jet<6>(1.0).coeffs(), 1e-12, "x /= x");
}

TEST(Jet, ReciprocalAndQuotientClosedForms) {
  // 1 / (a + tau) = sum (-1)^j tau^j / a^(j+1); 1 / (1 - tau) = sum tau^j.
  for (double a : {0.5, 1.7, -2.3}) {
    const auto x = Jet<7>::variable(a);
    const auto expected = coeffsOf<7>([&](int j) { return std::pow(-1.0, j) / std::pow(a, j + 1); });
    expectCoeffs<7>(1.0 / x, expected, 1e-14, "1/x");
    expectCoeffs<7>(Jet<7>(1.0) / x, expected, 1e-14, "Jet(1)/x");
  }
  expectCoeffs<7>(1.0 / Jet<7>::variable(1.0, -1.0), coeffsOf<7>([](int) { return 1.0; }), 1e-15, "geometric");
}

TEST(Jet, DivisionByZeroValueFollowsIeee) {
  // Documented: a divisor with c_0 == 0 gives +-inf / NaN coefficients, no exception.
  const auto tau = Jet<3>::variable(0.0);
  const Jet<3> q = (1.0 + tau) / tau;
  EXPECT_EQ(q[0], std::numeric_limits<double>::infinity());
  EXPECT_FALSE(isfinite(q));
  EXPECT_TRUE(isinf(q) || isnan(q));
  const Jet<3> r = 1.0 / Jet<3>(0.0);
  EXPECT_TRUE(std::isinf(r[0]));
  EXPECT_FALSE(isfinite(r));
  EXPECT_TRUE(isfinite(tau));
  EXPECT_FALSE(isnan(tau));
  EXPECT_FALSE(isinf(tau));
  Jet<3> n = tau;
  n[2] = std::nan("");
  EXPECT_TRUE(isnan(n));
  EXPECT_FALSE(isinf(n));
}

TEST(Jet, SinCosExpLogClosedForms) {
  for (double a : {0.0, 0.4, -1.3, 2.9}) {
    const auto x = Jet<7>::variable(a);
    const auto sinC = coeffsOf<7>([&](int j) { return std::sin(a + j * kPi / 2) / factorial(j); });
    const auto cosC = coeffsOf<7>([&](int j) { return std::cos(a + j * kPi / 2) / factorial(j); });
    expectCoeffs<7>(sin(x), sinC, 1e-14, "sin");
    expectCoeffs<7>(cos(x), cosC, 1e-14, "cos");
    Jet<7> s, c;
    sincos(x, s, c);
    expectCoeffs<7>(s, sinC, 1e-14, "sincos s");
    expectCoeffs<7>(c, cosC, 1e-14, "sincos c");
    Jet<7> y = x;
    sincos(y, y, c);  // aliasing input and output
    expectCoeffs<7>(y, sinC, 1e-14, "sincos aliased");
    expectCoeffs<7>(exp(x), coeffsOf<7>([&](int j) { return std::exp(a) / factorial(j); }), 1e-14, "exp");
  }
  // Chain rule through a scaled variable: sin(w tau) = sum (-1)^m w^(2m+1) tau^(2m+1) / (2m+1)!.
  const double w = 3.0;
  expectCoeffs<7>(sin(Jet<7>::variable(0.0, w)),
                  coeffsOf<7>([&](int j) { return j % 2 ? std::pow(-1.0, j / 2) * std::pow(w, j) / factorial(j) : 0.0; }),
                  1e-14, "sin(w tau)");
  for (double a : {0.3, 1.0, 4.5}) {
    const auto x = Jet<7>::variable(a);
    expectCoeffs<7>(log(x),
                    coeffsOf<7>([&](int j) { return j == 0 ? std::log(a) : std::pow(-1.0, j + 1) / (j * std::pow(a, j)); }),
                    1e-13, "log");
    // sqrt and real powers: binomial series.
    expectCoeffs<7>(sqrt(x), coeffsOf<7>([&](int j) { return binom(0.5, j) * std::pow(a, 0.5 - j); }), 1e-13, "sqrt");
    for (double r : {-1.5, 0.3, 2.7})
      expectCoeffs<7>(pow(x, r), coeffsOf<7>([&](int j) { return binom(r, j) * std::pow(a, r - j); }), 1e-12, "pow");
    expectCoeffs<7>(pow(x, Jet<7>(1.3)), pow(x, 1.3).coeffs(), 1e-12, "pow(jet, jet)");
    expectCoeffs<7>(pow(2.0, x), coeffsOf<7>([&](int j) { return std::pow(2.0, a) * std::pow(std::log(2.0), j) / factorial(j); }),
                    1e-13, "2^x");
  }
}

TEST(Jet, TrigonometricInversesClosedFormsAtZero) {
  const auto t = Jet<7>::variable(0.0);
  expectCoeffs<7>(tan(t), {0, 1, 0, 1.0 / 3, 0, 2.0 / 15, 0, 17.0 / 315}, 1e-15, "tan");
  expectCoeffs<7>(atan(t), {0, 1, 0, -1.0 / 3, 0, 1.0 / 5, 0, -1.0 / 7}, 1e-15, "atan");
  expectCoeffs<7>(asin(t), {0, 1, 0, 1.0 / 6, 0, 3.0 / 40, 0, 5.0 / 112}, 1e-15, "asin");
  expectCoeffs<7>(acos(t), {kPi / 2, -1, 0, -1.0 / 6, 0, -3.0 / 40, 0, -5.0 / 112}, 1e-15, "acos");
  expectCoeffs<7>(sinh(t), {0, 1, 0, 1.0 / 6, 0, 1.0 / 120, 0, 1.0 / 5040}, 1e-15, "sinh");
  expectCoeffs<7>(cosh(t), {1, 0, 0.5, 0, 1.0 / 24, 0, 1.0 / 720, 0}, 1e-15, "cosh");
  expectCoeffs<7>(tanh(t), {0, 1, 0, -1.0 / 3, 0, 2.0 / 15, 0, -17.0 / 315}, 1e-14, "tanh");
}

TEST(Jet, InverseFunctionIdentitiesAwayFromZero) {
  for (double a : {-0.8, 0.25, 0.9}) {
    const auto x = Jet<6>::variable(a, 0.7);
    expectCoeffs<6>(sin(asin(x)), x.coeffs(), 1e-12, "sin(asin x)");
    expectCoeffs<6>(cos(acos(x)), x.coeffs(), 1e-12, "cos(acos x)");
    expectCoeffs<6>(tan(atan(x)), x.coeffs(), 1e-12, "tan(atan x)");
    expectCoeffs<6>(exp(log(x + 2.0)), (x + 2.0).coeffs(), 1e-12, "exp(log x)");
    expectCoeffs<6>(square(sqrt(x + 2.0)), (x + 2.0).coeffs(), 1e-12, "sqrt^2");
    const auto hyp = square(cosh(x)) - square(sinh(x));
    expectCoeffs<6>(hyp, Jet<6>(1.0).coeffs(), 1e-12, "cosh^2 - sinh^2");
  }
}

TEST(Jet, Atan2RecoversTheAngleInEveryQuadrant) {
  // atan2(r sin(a + w tau), r cos(a + w tau)) = a + w tau exactly, for a in all four quadrants.
  for (double a : {0.3, 2.0, 3.0, -0.5, -2.5, -3.0}) {
    const auto th = Jet<7>::variable(a, 1.3);
    const double r = 2.5;
    const auto ang = atan2(r * sin(th), r * cos(th));
    expectCoeffs<7>(ang, th.coeffs(), 1e-13, "atan2");
  }
  // Against atan(y / x) for x > 0.
  const auto t = Jet<5>::variable(0.2);
  const Jet<5> y = 1.0 + 0.3 * sin(t), x = cos(2.0 * t) + 1.5;
  expectCoeffs<5>(atan2(y, x), atan(y / x).coeffs(), 1e-13, "atan2 vs atan");
}

TEST(Jet, SingularPointsOfInversesAndRoots) {
  // asin / acos at |c_0| == 1: value exact, the series does not exist (higher terms non-finite).
  const auto one = Jet<4>::variable(1.0, -1.0);
  EXPECT_DOUBLE_EQ(asin(one).value(), kPi / 2);
  EXPECT_FALSE(isfinite(asin(one)));
  EXPECT_DOUBLE_EQ(acos(Jet<4>::variable(-1.0)).value(), kPi);
  EXPECT_FALSE(isfinite(acos(Jet<4>::variable(-1.0))));
  // A constant argument stays finite.
  EXPECT_TRUE(isfinite(asin(Jet<4>(1.0))));
  EXPECT_DOUBLE_EQ(asin(Jet<4>(-1.0)).value(), -kPi / 2);
  EXPECT_TRUE(isfinite(acos(Jet<4>(1.0))));
  EXPECT_DOUBLE_EQ(acos(Jet<4>(1.0)).value(), 0.0);
  // sqrt: zero series -> zero (norm of a zero vector); sqrt(tau) has no series.
  const Jet<4> z = sqrt(Jet<4>(0.0));
  EXPECT_TRUE(isfinite(z));
  EXPECT_EQ(z.value(), 0.0);
  EXPECT_FALSE(isfinite(sqrt(Jet<4>::variable(0.0))));
  // pow with c_0 == 0: integer exponent exact, non-integer has no series.
  expectCoeffs<4>(pow(Jet<4>::variable(0.0), 3.0), {0, 0, 0, 1, 0}, 0.0, "tau^3");
  EXPECT_FALSE(isfinite(pow(Jet<4>::variable(0.0), 2.5)));
  EXPECT_FALSE(isfinite(log(Jet<4>::variable(0.0))));
}

TEST(Jet, AbsFollowsTheSignOfTheValue) {
  const auto x = Jet<3>::variable(-0.5, 2.0);
  expectCoeffs<3>(abs(x), (-x).coeffs(), 0.0, "abs negative");
  expectCoeffs<3>(abs(-x), (-x).coeffs(), 0.0, "abs positive");
  expectCoeffs<3>(fabs(x), (-x).coeffs(), 0.0, "fabs");
}

TEST(Jet, ComparisonsUseTheValueOnly) {
  const Jet<3> a(std::array<double, 4>{1.0, 5.0, 0, 0});
  const Jet<3> b(std::array<double, 4>{1.0, -5.0, 0, 0});
  EXPECT_TRUE(a == b);  // same c_0: equal for branching purposes
  EXPECT_FALSE(a != b);
  EXPECT_TRUE(a <= b && a >= b);
  EXPECT_FALSE(a < b || a > b);
  const Jet<3> c = 2.0;
  EXPECT_TRUE(a < c && c > a && a < 1.5 && 1.5 > a && 0.5 < a && a > 0.5);
  EXPECT_TRUE(a == 1.0 && 1.0 == a && a != 2.0 && 2.0 != a && a <= 1.0 && 1.0 >= a);
  EXPECT_EQ(std::max(a, c).value(), 2.0);
}

TEST(Jet, DerivativeAndTruncate) {
  // d/dtau of the sin expansion is the cos expansion one order lower.
  const double a = 0.7;
  const auto x = Jet<7>::variable(a);
  const Jet<6> ds = derivative(sin(x));
  expectCoeffs<6>(ds, cos(Jet<6>::variable(a)).coeffs(), 1e-14, "sin'");
  // Two derivatives of exp(2 tau): 4 exp(2 tau), order K - 2.
  const Jet<5> dde = derivative(derivative(exp(Jet<7>::variable(0.0, 2.0))));
  expectCoeffs<5>(dde, (4.0 * exp(Jet<5>::variable(0.0, 2.0))).coeffs(), 1e-13, "exp''");
  // derivative(p).eval == numeric derivative of p.eval
  const Jet<5> p(std::array<double, 6>{0.2, -1.0, 0.5, 2.0, -0.3, 0.1});
  const double h = 1e-5;
  for (double tau : {-0.4, 0.0, 0.3})
    EXPECT_NEAR(derivative(p).eval(tau), (p.eval(tau + h) - p.eval(tau - h)) / (2 * h), 1e-8);
  const Jet<3> tr = truncate<3>(sin(x));
  expectCoeffs<3>(tr, sin(Jet<3>::variable(a)).coeffs(), 1e-15, "truncate");
  EXPECT_EQ((truncate<7, 7>(x)[1]), 1.0);
  EXPECT_EQ(contacto::valueOf(x), a);
  EXPECT_EQ(contacto::valueOf(3.0), 3.0);
}

namespace {

// Composed test functions, written once for double and jets (ADL picks the jet overloads).
struct Composed {
  const char* name;
  int id;
};

template <class T>
T composed(int id, const T& t) {
  using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cos, std::cosh, std::exp, std::log,
      std::pow, std::sin, std::sinh, std::sqrt, std::tan, std::tanh;
  switch (id) {
    case 0: return sin(exp(t));
    case 1: return cos(t) * exp(-t * t) / (1.0 + t * t);
    case 2: return sqrt(2.0 + sin(t)) * log(3.0 + t);
    case 3: return tan(0.5 * t) + atan(2.0 * t);
    case 4: return atan2(sin(t) + 0.5, -1.2 + 0.1 * t) + atan2(1.0 + 0.3 * sin(t), cos(2.0 * t) + 1.5);
    case 5: return asin(0.5 * sin(t)) + acos(0.3 * cos(t));
    case 6: return pow(2.0 + cos(t), 1.7) + pow(1.0 + t * t, 3) + 1.0 / (2.0 - t);
    case 7: return tanh(t) * cosh(0.5 * t) - sinh(0.2 * t) + abs(t - 5.0);
    default: return T(0.0);
  }
}

constexpr int kComposed = 8;

template <int K>
double maxTruncationError(int id, double t0, double h) {
  const Jet<K> f = composed(id, Jet<K>::variable(t0));
  double err = 0.0;
  for (int i = -20; i <= 20; ++i) {
    const double tau = h * i / 20.0;
    err = std::max(err, std::abs(f.eval(tau) - composed(id, t0 + tau)));
  }
  return err;
}

template <int K>
void checkConvergenceOrder(double t0) {
  for (int id = 0; id < kComposed; ++id) {
    // Error of the order-K expansion on [-h, h] is ~ C h^(K+1): halving h divides it by 2^(K+1).
    const double h1 = K <= 5 ? 0.05 : 0.1, h2 = h1 / 2;
    const double e1 = maxTruncationError<K>(id, t0, h1), e2 = maxTruncationError<K>(id, t0, h2);
    ASSERT_GT(e2, 0.0) << "function " << id;
    const double slope = std::log2(e1 / e2);
    EXPECT_GT(slope, K + 0.6) << "function " << id << " K=" << K << " e1=" << e1 << " e2=" << e2;
    EXPECT_LT(slope, K + 2.4) << "function " << id << " K=" << K << " e1=" << e1 << " e2=" << e2;
    if (K >= 5) {
      EXPECT_LT(e2, 1e-6) << "function " << id;
    }
  }
}

}  // namespace

TEST(Jet, ComposedFunctionsConvergeLikeHToTheOrderPlusOne) {
  checkConvergenceOrder<3>(0.3);
  checkConvergenceOrder<5>(0.3);
  checkConvergenceOrder<7>(0.3);
  checkConvergenceOrder<5>(-0.45);
}

TEST(Jet, ComposedFunctionsMatchFiniteDifferences) {
  // c_1 = f'(t0), c_2 = f''(t0) / 2, c_3 = f'''(t0) / 6 against central differences of the double code.
  for (int id = 0; id < kComposed; ++id) {
    for (double t0 : {-0.3, 0.2, 0.6}) {
      const Jet<5> f = composed(id, Jet<5>::variable(t0));
      auto g = [&](double t) { return composed(id, t); };
      EXPECT_NEAR(f[0], g(t0), 1e-14 * std::max(1.0, std::abs(g(t0)))) << id;
      const double h = 1e-4;
      const double d1 = (g(t0 + h) - g(t0 - h)) / (2 * h);
      const double d2 = (g(t0 + h) - 2 * g(t0) + g(t0 - h)) / (h * h);
      const double H = 2e-3;
      const double d3 = (g(t0 + 2 * H) - 2 * g(t0 + H) + 2 * g(t0 - H) - g(t0 - 2 * H)) / (2 * H * H * H);
      EXPECT_NEAR(f[1], d1, 1e-7 * std::max(1.0, std::abs(d1))) << id << " t0=" << t0;
      EXPECT_NEAR(f[2], d2 / 2, 1e-4 * std::max(1.0, std::abs(d2))) << id << " t0=" << t0;
      EXPECT_NEAR(f[3], d3 / 6, 1e-3 * std::max(1.0, std::abs(d3))) << id << " t0=" << t0;
    }
  }
}

TEST(Jet, OrderFiveOnPointTwoSecondIntervals) {
  // Issue 2: the order-5 Taylor error of a known smooth function on 0.2 s intervals, measured.
  // Lagrange remainder: |err| <= max|f^(6)| h^6 / 6! with h = 0.1, so a sinusoid of angular
  // frequency w stays below 1e-6 iff w^6 <= 720, i.e. w <= 2.99 rad/s (0.48 Hz).
  auto measure = [](auto f, double T) {
    double worst = 0.0;
    const double hw = 0.1;
    for (double ta = 0.0; ta < T - 1e-12; ta += 2 * hw) {
      const double tm = ta + hw;
      const Jet<5> g = f(Jet<5>::variable(tm));
      for (int i = -50; i <= 50; ++i) {
        const double tau = hw * i / 50.0;
        worst = std::max(worst, std::abs(g.eval(tau) - f(tm + tau)));
      }
    }
    return worst;
  };
  // Brief's example sin(2 pi 0.5 t) + 0.3 cos(3 t): max|f^(6)| <= pi^6 + 0.3 * 3^6 = 1180.
  auto example = [](auto t) {
    using std::cos, std::sin;
    return sin(2 * kPi * 0.5 * t) + 0.3 * cos(3.0 * t);
  };
  const double eExample = measure(example, 10.0);
  const double bound = (std::pow(kPi, 6) + 0.3 * std::pow(3.0, 6)) * std::pow(0.1, 6) / 720.0;
  RecordProperty("max_error_sin_pi_t_plus_0p3cos3t", std::to_string(eExample));
  std::printf("order-5, 0.2 s intervals: sin(pi t) + 0.3 cos(3 t): max error %.3e (Lagrange bound %.3e)\n",
              eExample, bound);
  EXPECT_LE(eExample, bound);
  EXPECT_GT(eExample, 0.5 * bound);  // the bound is nearly attained: the measurement is meaningful
  // A walking-like joint motion with content up to 2.5 rad/s (about 0.4 Hz): below 1e-6.
  auto walking = [](auto t) {
    using std::cos, std::sin;
    return 0.4 * sin(1.2 * t) + 0.25 * cos(2.5 * t + 0.3) + 0.1 * sin(0.5 * t);
  };
  const double eWalk = measure(walking, 10.0);
  std::printf("order-5, 0.2 s intervals: 0.4 sin(1.2t) + 0.25 cos(2.5t+0.3) + 0.1 sin(0.5t): max error %.3e\n", eWalk);
  EXPECT_LT(eWalk, 1e-6);
  EXPECT_LE(eWalk, (0.4 * std::pow(1.2, 6) + 0.25 * std::pow(2.5, 6) + 0.1 * std::pow(0.5, 6)) * 1e-6 / 720.0);
}
