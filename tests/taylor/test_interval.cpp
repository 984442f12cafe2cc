// Interval arithmetic (taylor/interval.hpp) against independent references: exact error terms
// of the IEEE operations (fma), long double evaluations (64-bit mantissa: 2^11 times finer than
// the widening), dense sampling of known functions for containment and for the tightness factor,
// and Jet<K, long double> Taylor coefficients for the enclosures of Jet<K, Interval>.
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "contacto/taylor/interval.hpp"
#include "contacto/taylor/jet.hpp"

using contacto::Interval;
using contacto::Jet;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool containsLong(const Interval& x, long double v) { return x.lower() <= v && v <= x.upper(); }

/// Number of doubles strictly between the bounds, roughly (width in ulps of the larger bound).
double widthInUlps(const Interval& x) {
  const double ulp = std::nextafter(x.mag(), kInf) - x.mag();
  return (x.upper() - x.lower()) / ulp;
}

}  // namespace

TEST(Interval, SumOfDecimalsContainsTheExactReal) {
  // 0.1 + 0.2 is not a double: RN gives 0.30000000000000004. The exact sum of the two doubles
  // fits a long double (55 significant bits); the enclosure must contain it and not be a point.
  const Interval s = Interval(0.1) + Interval(0.2);
  const long double exact = static_cast<long double>(0.1) + static_cast<long double>(0.2);
  EXPECT_TRUE(containsLong(s, exact));
  EXPECT_LT(s.lower(), s.upper());
  EXPECT_LT(s.lower(), 0.1 + 0.2);  // the RN result itself is above the exact sum here ...
  EXPECT_GT(static_cast<long double>(0.1 + 0.2), exact);  // ... which the lower bound must not trust
  EXPECT_LE(widthInUlps(s), 4.0);
  // 1/3 is below RN(1/3) or above: either way contained, and the enclosure is a few ulps wide.
  const Interval third = Interval(1.0) / 3.0;
  EXPECT_TRUE(containsLong(third, 1.0L / 3.0L));
  EXPECT_LE(widthInUlps(third), 4.0);
}

TEST(Interval, BasicOperationsContainTheExactResultOfRandomOperands) {
  // Exact errors: a*b = p + fma(a, b, -p) exactly, a/b = q + (a - q b)/b with a - q b = fma(-q, b, a)
  // exactly, a+b = s + e (TwoSum). The exact value lies in [lo, hi] iff the bound test below holds.
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-40, 40);
  for (int i = 0; i < 10000; ++i) {
    const double a = std::ldexp(mant(rng), expo(rng)), b = std::ldexp(mant(rng), expo(rng));
    if (a == 0.0 || b == 0.0) continue;
    const double p = a * b, pe = std::fma(a, b, -p);
    const Interval P = Interval(a) * Interval(b);
    EXPECT_TRUE(P.lower() < p || (P.lower() == p && pe >= 0.0)) << a << " * " << b;
    EXPECT_TRUE(P.upper() > p || (P.upper() == p && pe <= 0.0)) << a << " * " << b;
    EXPECT_LE(widthInUlps(P), 5.0);
    const double q = a / b, qr = std::fma(-q, b, a);  // a - q b, exact; sign of (a/b - q) = sign(qr / b)
    const Interval Q = Interval(a) / Interval(b);
    const bool above = (qr > 0) == (b > 0) && qr != 0.0;
    const bool below = (qr > 0) != (b > 0) && qr != 0.0;
    EXPECT_TRUE(Q.lower() < q || (Q.lower() == q && !below)) << a << " / " << b;
    EXPECT_TRUE(Q.upper() > q || (Q.upper() == q && !above)) << a << " / " << b;
    const double s = a + b, bb = s - a, se = (a - (s - bb)) + (b - bb);  // TwoSum: a + b = s + se exactly
    const Interval S = Interval(a) + Interval(b);
    EXPECT_TRUE(S.lower() < s || (S.lower() == s && se >= 0.0));
    EXPECT_TRUE(S.upper() > s || (S.upper() == s && se <= 0.0));
    const double sq = std::sqrt(std::fabs(a)), sqe = std::fma(-sq, sq, std::fabs(a));  // |a| - sq^2
    const Interval SQ = sqrt(Interval(std::fabs(a)));
    EXPECT_TRUE(SQ.lower() < sq || (SQ.lower() == sq && sqe >= 0.0));
    EXPECT_TRUE(SQ.upper() > sq || (SQ.upper() == sq && sqe <= 0.0));
  }
}

TEST(Interval, IntervalOperandsAndSpecialCases) {
  const Interval a(-1.0, 2.0), b(3.0, 4.0);
  const Interval p = a * b;
  EXPECT_LE(p.lower(), -4.0);
  EXPECT_GE(p.upper(), 8.0);
  EXPECT_GT(p.lower(), -4.0 - 1e-14);
  EXPECT_LT(p.upper(), 8.0 + 1e-14);
  const Interval sq = square(a);  // [0, 4], not a * a = [-2, 4]
  EXPECT_EQ(sq.lower(), 0.0);
  EXPECT_GE(sq.upper(), 4.0);
  const Interval aa = a * a;
  EXPECT_LE(aa.lower(), -2.0);
  // Division by an interval containing 0: unbounded.
  const Interval d = b / a;
  EXPECT_TRUE(std::isinf(d.lower()) && std::isinf(d.upper()));
  // 0 * entire = 0 (IEEE 1788), [1, 2] * entire = entire, NaN propagates as invalid.
  const Interval z = Interval(0.0) * Interval::entire();  // 0, widened by the smallest subnormal
  EXPECT_TRUE(z.contains(0.0));
  EXPECT_LE(z.mag(), 1e-320);
  const Interval e = Interval(1.0, 2.0) * Interval::entire();
  EXPECT_EQ(e.lower(), -kInf);
  EXPECT_EQ(e.upper(), kInf);
  const Interval half = Interval(0.0, 1.0) * Interval(1.0, kInf);  // [0, inf]
  EXPECT_LE(half.lower(), 0.0);
  EXPECT_EQ(half.upper(), kInf);
  EXPECT_FALSE(sqrt(Interval(-2.0, -1.0)).isValid());
  EXPECT_FALSE((Interval::invalid() + 1.0).isValid());
  EXPECT_FALSE((Interval::invalid() * Interval(2.0)).isValid());
  EXPECT_FALSE((Interval(2.0) * std::numeric_limits<double>::quiet_NaN()).isValid());
  const Interval r = sqrt(Interval(-1e-20, 4.0));  // the domain part: [0, 2]
  EXPECT_EQ(r.lower(), 0.0);
  EXPECT_GE(r.upper(), 2.0);
  // Overflow of a bound: up(+inf) stays +inf; the upper bound of a huge product is +inf.
  const Interval big = Interval(1e300) * Interval(1e300);
  EXPECT_EQ(big.upper(), kInf);
  EXPECT_TRUE(abs(Interval(-3.0, 1.0)).lower() == 0.0 && abs(Interval(-3.0, 1.0)).upper() == 3.0);
  EXPECT_TRUE(Interval(-1.0, 1.0).containsZero());
  EXPECT_TRUE(Interval(0.5, 1.0).certainlyPositive());
  EXPECT_FALSE(Interval(0.0, 1.0).certainlyPositive());
}

TEST(Interval, SinCosOfPointsContainTheLongDoubleValues) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-200.0, 200.0);
  double worst_ulps = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double x = (i < 5000) ? u(rng) : u(rng) / 100.0;
    Interval s, c;
    contacto::scalarSinCos(Interval(x), s, c);
    EXPECT_TRUE(containsLong(s, std::sin(static_cast<long double>(x)))) << "sin " << x << " " << s;
    EXPECT_TRUE(containsLong(c, std::cos(static_cast<long double>(x)))) << "cos " << x << " " << c;
    // Tight: about 20 ulps of max(1, |x|) (each of the ~25 interval operations widens by up to
    // 2 ulps; the reduction by pi/2 costs ulps of |x|). Measured: at most 4e-15.
    EXPECT_LE(s.upper() - s.lower(), 6e-15 * std::max(1.0, std::fabs(x)));
    EXPECT_LE(c.upper() - c.lower(), 6e-15 * std::max(1.0, std::fabs(x)));
    worst_ulps = std::max(worst_ulps, (s.upper() - s.lower()) / std::max(1.0, std::fabs(x)) / 2.2e-16);
  }
  // Exact multiples of pi/2 and their neighbours (where the quadrant changes).
  for (int k = -12; k <= 12; ++k)
    for (double d : {-1e-12, 0.0, 1e-12}) {
      const double x = k * std::numbers::pi / 2 + d;
      Interval s, c;
      contacto::scalarSinCos(Interval(x), s, c);
      EXPECT_TRUE(containsLong(s, std::sin(static_cast<long double>(x)))) << x;
      EXPECT_TRUE(containsLong(c, std::cos(static_cast<long double>(x)))) << x;
    }
  RecordProperty("worst_sin_width_ulps", std::to_string(worst_ulps));
}

TEST(Interval, SinCosOfIntervalsContainSamplesAndAreTight) {
  // 10,000 samples inside each random interval are contained, and the enclosure is at most a
  // hair wider than the sampled range (the algorithm is exact up to rounding: end values and
  // the extrema it contains).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> centre(-10.0, 10.0), width(0.0, 4.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double a = centre(rng), b = a + (trial % 4 == 0 ? width(rng) : width(rng) * 0.01);
    Interval s, c;
    contacto::scalarSinCos(Interval(a, b), s, c);
    long double smin = 2, smax = -2, cmin = 2, cmax = -2;
    for (int i = 0; i <= 10000; ++i) {
      const long double t = a + (static_cast<long double>(b) - a) * i / 10000.0L;
      const long double st = std::sin(t), ct = std::cos(t);
      smin = std::min(smin, st);
      smax = std::max(smax, st);
      cmin = std::min(cmin, ct);
      cmax = std::max(cmax, ct);
      ASSERT_TRUE(containsLong(s, st)) << a << " " << b << " t " << static_cast<double>(t);
      ASSERT_TRUE(containsLong(c, ct)) << a << " " << b;
    }
    // The sampled range misses at most the curvature between samples at each of its two ends:
    // 2 x (b - a)^2 / 1e8 / 8.
    const double gap = 2.0 * (b - a) * (b - a) / 8e8 + 1e-15;
    EXPECT_LE(s.upper() - s.lower(), static_cast<double>(smax - smin) + gap + 1e-14);
    EXPECT_LE(c.upper() - c.lower(), static_cast<double>(cmax - cmin) + gap + 1e-14);
  }
  Interval s, c;
  contacto::scalarSinCos(Interval(-100.0, 100.0), s, c);
  EXPECT_EQ(s.lower(), -1.0);
  EXPECT_EQ(s.upper(), 1.0);
}

TEST(Interval, NaturalExtensionOfAKnownFunctionEnclosesItsRange) {
  // f(x) = x^2 sin(x) + cos(3 x) / (2 + x) on [0.3, 0.5]: true range by dense sampling in long
  // double; the natural interval extension (dependency effect included) must contain all 10,000
  // samples and be within a factor 3 of the sampled range (measured: about 1.9).
  const double a = 0.3, b = 0.5;
  const Interval X(a, b);
  const Interval F = square(X) * sin(X) + cos(3.0 * X) / (2.0 + X);
  long double lo = 1e9, hi = -1e9;
  for (int i = 0; i <= 10000; ++i) {
    const long double x = a + (static_cast<long double>(b) - a) * i / 10000.0L;
    const long double f = x * x * std::sin(x) + std::cos(3 * x) / (2 + x);
    lo = std::min(lo, f);
    hi = std::max(hi, f);
    ASSERT_TRUE(containsLong(F, f));
  }
  const double factor = (F.upper() - F.lower()) / static_cast<double>(hi - lo);
  EXPECT_LT(factor, 3.0);
  RecordProperty("overestimation_factor", std::to_string(factor));
}

namespace {

/// g(tau) = sin(q(tau)) * sqrt(1 + q(tau)^2) / (3 + q(tau)) with q a polynomial: the kind of
/// composition the kinematics runs (sin / cos of a joint, products, sqrt, division).
template <int K, class T>
Jet<K, T> composed(const Jet<K, T>& q) {
  return sin(q) * sqrt(1.0 + square(q)) / (3.0 + q);
}

/// Taylor coefficients of the joint polynomial q(t) = 0.2 + 0.8 t - 0.5 t^2 + 0.3 t^3 about t0.
template <class T>
void jointCoefficients(const T& t0, T* c) {
  c[0] = 0.2 + t0 * (0.8 + t0 * (-0.5 + t0 * 0.3));
  c[1] = 0.8 + t0 * (-1.0 + t0 * 0.9);
  c[2] = -0.5 + t0 * 0.9;
  c[3] = T(0.3);
}

}  // namespace

TEST(IntervalJet, PointExpansionContainsTheLongDoubleCoefficients) {
  constexpr int K = 6;
  for (double t0 : {-0.7, 0.0, 0.35, 1.2}) {
    Jet<K, Interval> qi;
    Jet<K, long double> ql;
    Interval ci[4];
    long double cl[4];
    jointCoefficients(Interval(t0), ci);
    jointCoefficients(static_cast<long double>(t0), cl);
    for (int j = 0; j < 4; ++j) {
      qi[j] = ci[j];
      ql[j] = cl[j];
    }
    const auto gi = composed(qi);
    const auto gl = composed(ql);
    for (int j = 0; j <= K; ++j) {
      EXPECT_TRUE(containsLong(gi[j], gl[j])) << "t0 " << t0 << " coefficient " << j << " " << gi[j];
      // Rounding level (measured up to 8e-13 on the small high-order coefficients).
      EXPECT_LE(gi[j].upper() - gi[j].lower(), 2e-12 * std::max(1.0L, std::fabs(gl[j])));
    }
  }
}

TEST(IntervalJet, HullExpansionContainsTheCoefficientsAtEveryPointAndShrinksWithTheInterval) {
  // Expansion at the interval [t_a, t_b]: q's coefficients enclosed over the interval (interval
  // Horner), the composition run on Jet<K, Interval>. For 10,000 points t0 of the interval the
  // long double coefficients at t0 are inside; the value's enclosure (c_0) is within a factor 3
  // of its sampled range; and every coefficient's width shrinks linearly with the interval
  // (halving the interval at least divides it by 1.6): the O(h) width the remainder term needs.
  // (The width of a higher coefficient is not a small multiple of ITS range, which can be tiny:
  // it comes from the dependency effect of the recurrences on all the lower ones.)
  constexpr int K = 5;
  double previous[K + 1] = {};
  for (int level = 0; level < 3; ++level) {
    const double ta = 0.30, tb = 0.30 + 0.04 / (1 << level);
    Interval ci[4];
    jointCoefficients(Interval(ta, tb), ci);
    Jet<K, Interval> qi;
    for (int j = 0; j < 4; ++j) qi[j] = ci[j];
    const auto gi = composed(qi);
    long double lo = 1e30L, hi = -1e30L;
    for (int i = 0; i <= 10000; ++i) {
      const long double t0 = ta + (static_cast<long double>(tb) - ta) * i / 10000.0L;
      long double cl[4];
      jointCoefficients(t0, cl);
      Jet<K, long double> ql;
      for (int j = 0; j < 4; ++j) ql[j] = cl[j];
      const auto gl = composed(ql);
      for (int j = 0; j <= K; ++j)
        ASSERT_TRUE(containsLong(gi[j], gl[j])) << "coefficient " << j << " at " << static_cast<double>(t0);
      lo = std::min(lo, gl[0]);
      hi = std::max(hi, gl[0]);
    }
    const double factor = (gi[0].upper() - gi[0].lower()) / static_cast<double>(hi - lo);
    EXPECT_LT(factor, 3.0);
    for (int j = 0; j <= K; ++j) {
      const double width = gi[j].upper() - gi[j].lower();
      if (level > 0) {
        EXPECT_LT(width, previous[j] / 1.6) << "coefficient " << j << " level " << level;
      }
      previous[j] = width;
    }
    RecordProperty("value_factor_level" + std::to_string(level), std::to_string(factor));
  }
}

TEST(IntervalJet, DoubleJetsAreUnchangedByTheCoefficientTemplate) {
  // Jet<K> is Jet<K, double>: the same recurrences, the same numbers as a Jet<K, long double>
  // rounded (to double accuracy).
  const auto x = Jet<5>::variable(0.4, 0.7);
  const auto g = composed(x);
  Jet<5, long double> xl;
  xl[0] = 0.4L;
  xl[1] = 0.7L;
  const auto gl = composed(xl);
  for (int j = 0; j <= 5; ++j) EXPECT_NEAR(g[j], static_cast<double>(gl[j]), 1e-14 * std::max(1.0L, std::fabs(gl[j])));
  static_assert(std::is_same_v<Jet<5>, Jet<5, double>>);
  static_assert(std::is_same_v<decltype(g[0]), const double&>);
}

TEST(IntervalJet, MidpointRadiusProductsContainEveryProductAndStayWithin1Point5OfInfSup) {
  // Jet<K, Interval> products (cauchyProduct / cauchySquare in interval.hpp: midpoint-radius, one
  // rounding per coefficient) against (1) long double Cauchy products of points drawn from the
  // operands (corners and random points; long double is 2^11 times finer than the widening) and
  // (2) the inf-sup loop: never more than 1.5 times as wide where the operands are wide, and at
  // the rounding level (a few 1e-16 of the magnitudes) where they are points.
  constexpr int K = 6;
  std::mt19937_64 rng(151);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), half(0.0, 1.0);
  std::uniform_int_distribution<int> expo(-30, 30), width_expo(0, 55);
  double worst_wide = 0.0;
  for (int trial = 0; trial < 5000; ++trial) {
    Jet<K, Interval> a, b;
    const double w = std::ldexp(1.0, -width_expo(rng));
    for (int j = 0; j <= K; ++j) {
      const double ca = std::ldexp(unit(rng), expo(rng)), cb = std::ldexp(unit(rng), expo(rng));
      const double ra = trial % 3 == 0 ? 0.0 : std::fabs(ca) * w * half(rng), rb = std::fabs(cb) * w * half(rng);
      a[j] = Interval(ca - ra, ca + ra);
      b[j] = Interval(cb - rb, cb + rb);
    }
    const Jet<K, Interval> p = a * b, sq = square(a);
    Jet<K, Interval> reference;  // inf-sup loop
    for (int k = 0; k <= K; ++k) {
      Interval s(0.0);
      for (int i = 0; i <= k; ++i) s += a[i] * b[k - i];
      reference[k] = s;
    }
    for (int k = 0; k <= K; ++k) {
      const double wp = p[k].upper() - p[k].lower(), wr = reference[k].upper() - reference[k].lower();
      if (wr > 1e-10 * reference[k].mag()) worst_wide = std::max(worst_wide, wp / wr);
      double magnitude = 0.0;
      for (int i = 0; i <= k; ++i) magnitude += a[i].mag() * b[k - i].mag();
      EXPECT_LE(wp, 1.5 * wr + 1e-14 * magnitude) << "coefficient " << k;
    }
    for (int s = 0; s < 12; ++s) {
      long double x[K + 1], y[K + 1];
      for (int j = 0; j <= K; ++j) {
        const double tx = s < 4 ? (s & 1) : half(rng), ty = s < 4 ? ((s >> 1) & 1) : half(rng);
        x[j] = a[j].lower() + (static_cast<long double>(a[j].upper()) - a[j].lower()) * tx;
        y[j] = b[j].lower() + (static_cast<long double>(b[j].upper()) - b[j].lower()) * ty;
      }
      for (int k = 0; k <= K; ++k) {
        long double c = 0.0L, c2 = 0.0L;
        for (int i = 0; i <= k; ++i) {
          c += x[i] * y[k - i];
          c2 += x[i] * x[k - i];
        }
        ASSERT_TRUE(containsLong(p[k], c)) << "trial " << trial << " coefficient " << k << " " << p[k];
        ASSERT_TRUE(containsLong(sq[k], c2)) << "trial " << trial << " coefficient " << k << " " << sq[k];
      }
    }
  }
  EXPECT_LE(worst_wide, 1.5);
  RecordProperty("worst_width_ratio_wide", std::to_string(worst_wide));
  // Non-finite operands fall back to the inf-sup loop: unbounded coefficients stay unbounded, the
  // others exact-or-enclosed, nothing NaN.
  Jet<2, Interval> u, v;
  u[0] = Interval(1.0, kInf);
  u[1] = Interval(2.0);
  v[0] = Interval(3.0);
  v[1] = Interval(-1.0, 1.0);
  const auto uv = u * v;
  EXPECT_TRUE(uv[0].contains(3.0) && uv[0].upper() == kInf && uv[0].lower() <= 3.0);
  EXPECT_TRUE(uv[1].isValid() && uv[1].lower() == -kInf && uv[1].upper() == kInf);
  const auto uu = square(u);
  EXPECT_TRUE(uu[0].isValid() && uu[0].lower() <= 1.0 && uu[0].upper() == kInf);
  // Products that overflow: the fallback's bounds, not a NaN.
  Jet<1, Interval> big;
  big[0] = Interval(1e200, 2e200);
  big[1] = Interval(1e200);
  const auto bb = big * big;
  EXPECT_FALSE(isfinite(bb[0]));  // [x, inf] or invalid (an overflowed bound), never finite
}
