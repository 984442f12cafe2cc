// First-order Taylor models (taylor/linear_taylor_model.hpp) against sampling: composed functions
// of d on [-h, h] and the Taylor coefficients of Jet<K, LinearTaylorModel> about t* = t_mid + d
// contain the double values at 2,000 sample points, and are tighter than the natural interval
// extension for small h (the wrapping they exist to remove).
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "contacto/taylor/jet.hpp"
#include "contacto/taylor/linear_taylor_model.hpp"

namespace contacto {
namespace {

using LTM = LinearTaylorModel;

/// Encloses the model's value at the point d: x0 + x1 d + r.
Interval at(const LTM& x, double d) { return x.value() + x.slope() * Interval(d) + x.remainder(); }

template <class T>
T composed(const T& x) {
  // sin(x) sqrt(2 + x) / (1.5 + cos(x)) - x * x
  using std::cos;
  using std::sin;
  using std::sqrt;
  return sin(x) * sqrt(T(2.0) + x) / (T(1.5) + cos(x)) - x * x;
}

TEST(LinearTaylorModel, ComposedFunctionsContainSamplesAndWrapLessThanIntervals) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double excess_model = 0.0, excess_natural = 0.0;  // (width - true range) / h^2, resp. / h
  for (const double h : {1e-3, 1e-2, 0.1, 0.3}) {
    for (int trial = 0; trial < 20; ++trial) {
      const double c = U(rng);
      const LTM x(Interval(c), Interval(1.0), Interval(0.0), h);  // x(d) = c + d
      const LTM f = composed(x);
      const Interval natural = composed(Interval(c - h, c + h));
      const Interval range = f.range();
      double lo = 1e300, hi = -1e300;
      for (int i = 0; i <= 2000; ++i) {
        const double d = -h + 2.0 * h * i / 2000;
        const double v = composed(c + d);
        EXPECT_TRUE(at(f, d).contains(v)) << "h " << h << " c " << c << " d " << d;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      EXPECT_LE(range.lower(), lo);
      EXPECT_GE(range.upper(), hi);
      // First order exact: the model's range exceeds the true range by O(h^2) only, where the
      // natural extension's excess is O(h) (each occurrence of x varies independently).
      EXPECT_LT(range.width(), (hi - lo) + 40.0 * h * h) << "h " << h;
      excess_model = std::max(excess_model, (range.width() - (hi - lo)) / (h * h));
      if (h <= 1e-2) excess_natural = std::max(excess_natural, (natural.width() - (hi - lo)) / h);
    }
  }
  std::printf("max excess over the true range: model %.3g h^2, natural extension %.3g h (h <= 1e-2)\n", excess_model,
              excess_natural);
}

TEST(LinearTaylorModel, NaturalExtensionOverestimatesToFirstOrder) {
  // The reference the models improve on: at h = 1e-3 the natural extension of the composed
  // function is wider than the true range by a first-order amount somewhere in [-1, 1].
  double worst = 0.0;
  for (int i = 0; i <= 200; ++i) {
    const double c = -1.0 + 2.0 * i / 200, h = 1e-3;
    const Interval natural = composed(Interval(c - h, c + h));
    const double true_width = std::abs(composed(c + h) - composed(c - h));  // monotone at this scale
    worst = std::max(worst, (natural.width() - true_width) / h);
  }
  EXPECT_GT(worst, 0.5);
}

TEST(LinearTaylorModel, JetCoefficientsAboutEveryExpansionPointAreEnclosed) {
  // Jet<4, LTM> of g(t) = composed(t) about t* = t_mid + d, d in [-h, h]: coefficient j encloses
  // g^(j)(t*) / j! for every t*, checked against Jet<4, double> at sampled t*.
  const double t_mid = 0.37, h = 0.05;
  Jet<4, LTM> t;
  t[0] = LTM(Interval(t_mid), Interval(1.0), Interval(0.0), h);
  t[1] = LTM(1.0);
  const Jet<4, LTM> g = composed(t);
  for (int i = 0; i <= 2000; ++i) {
    const double d = -h + 2.0 * h * i / 2000;
    Jet<4> td;
    td[0] = t_mid + d;
    td[1] = 1.0;
    const Jet<4> gd = composed(td);
    for (int j = 0; j <= 4; ++j)
      EXPECT_TRUE(at(g[j], d).contains(gd[j])) << "j " << j << " d " << d << " value " << gd[j];
  }
}

TEST(LinearTaylorModel, DivisionAndRootsThroughZeroAreEntireNotWrong) {
  const LTM x(Interval(0.0), Interval(1.0), Interval(0.0), 0.1);
  const LTM inv = LTM(1.0) / x;
  EXPECT_TRUE(std::isinf(inv.range().upper()) || std::isinf(inv.range().lower()));
  const LTM s = sqrt(x * x);  // |d|: the model cannot be smooth; its range still encloses
  for (double d : {-0.1, -0.03, 0.0, 0.05, 0.1}) EXPECT_TRUE(at(s, d).contains(std::abs(d))) << d;
}

}  // namespace
}  // namespace contacto
