#pragma once
/// \file
/// Interval arithmetic with outward rounding: every operation returns an interval that contains
/// the exact real result for every choice of the operands in their intervals (inclusion
/// isotonicity), so a computation run on `Interval` (or on `Jet<K, Interval>`) yields rigorous
/// enclosures of the exact real-arithmetic result. This is the arithmetic of the certificate
/// (issue 15, docs/certificate.md).
///
/// How outward rounding is done, and why not Boost.Interval: the operations are computed in the
/// default round-to-nearest mode and each bound is then pushed outwards by at least one spacing
/// of the doubles (`rounding::down` / `rounding::up`, proof at their definition). No rounding-mode
/// switch: no fesetround per operation (slow), no dependence on -frounding-math (without it GCC
/// may fold the negation tricks of upward-only schemes), and it stays correct with or without FMA
/// contraction. Boost.Interval's transcendental functions call the libm (not rigorous) unless an
/// external correctly rounded library is plugged in; here sin / cos are our own Taylor series
/// with a Lagrange remainder (interval.cpp), and sqrt uses the IEEE correctly rounded sqrt. The
/// price of rounding by widening is up to two ulps per operation instead of one.
///
/// Conventions: bounds are doubles with lo <= hi; [-inf, inf] is `entire()` (e.g. a division by
/// an interval containing 0). NaN bounds mean "invalid" (sqrt of a negative interval, overflow of
/// a bound): they propagate, and `isValid()` / `isfinite()` tell. Interval has no <, ==, ...:
/// a comparison of intervals has no single meaning; ask certainlyPositive() or the bounds.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <ostream>

#include <Eigen/Core>

#if defined(__FAST_MATH__)
#error "contacto/taylor/interval.hpp: -ffast-math breaks outward rounding (reassociation, no NaN / inf)"
#endif

namespace contacto {

namespace rounding {
// Let r = RN(x) be the round-to-nearest result of an exact real x. Then x lies within half a
// spacing of r, so between r's neighbours r- and r+. With d = |r| 2^-52 + 2^-1074 >= the
// spacing of the doubles at r (|r| 2^-52 >= ulp(r) for normal r, the exact scaling by 2^-52
// can only round up to a value >= the spacing, and 2^-1074 is the smallest spacing), r - d <= r-
// and r + d >= r+, and since RN is monotone RN(r - d) <= r- <= x <= r+ <= RN(r + d).
// Infinite r: down(-inf) = -inf, up(+inf) = +inf (right); down(+inf) / up(-inf) are NaN (an
// overflowed bound: the interval becomes invalid rather than wrong).

/// A double <= the exact value x whose round-to-nearest is r.
inline double down(double r) { return r - (std::fabs(r) * 0x1p-52 + 0x1p-1074); }
/// A double >= the exact value x whose round-to-nearest is r.
inline double up(double r) { return r + (std::fabs(r) * 0x1p-52 + 0x1p-1074); }
}  // namespace rounding

/// Closed interval [lo, hi] of reals with outward-rounded arithmetic.
class Interval {
 public:
  /// [0, 0].
  constexpr Interval() = default;
  /// The point [x, x] (implicit: a double is an exact real).
  constexpr Interval(double x) : lo_(x), hi_(x) {}  // NOLINT(google-explicit-constructor)
  /// [lo, hi]; the caller guarantees lo <= hi (use hull() otherwise).
  constexpr Interval(double lo, double hi) : lo_(lo), hi_(hi) {}

  static constexpr Interval entire() {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  static constexpr Interval invalid() {
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  }
  /// The smallest interval containing a and b (either order).
  static constexpr Interval hull(double a, double b) { return a <= b ? Interval(a, b) : Interval(b, a); }
  /// [c - r, c + r] rounded outwards (r >= 0).
  static Interval around(double c, double r) { return {rounding::down(c - r), rounding::up(c + r)}; }

  constexpr double lower() const { return lo_; }
  constexpr double upper() const { return hi_; }
  /// A double inside the interval (its midpoint up to rounding; 0 for entire()).
  double mid() const {
    if (std::isinf(lo_) || std::isinf(hi_)) return std::isinf(lo_) && std::isinf(hi_) ? 0.0 : (std::isinf(lo_) ? hi_ : lo_);
    return std::clamp(0.5 * lo_ + 0.5 * hi_, lo_, hi_);
  }
  /// An upper bound of max(hi - m, m - lo) for m = mid(): [m - radius, m + radius] contains the interval.
  double radius() const {
    const double m = mid();
    return rounding::up(std::max(hi_ - m, m - lo_));
  }
  /// An upper bound of hi - lo.
  double width() const { return rounding::up(hi_ - lo_); }
  /// max |x| over the interval (exact).
  double mag() const { return std::max(std::fabs(lo_), std::fabs(hi_)); }
  /// min |x| over the interval (exact).
  double mig() const { return (lo_ <= 0.0 && hi_ >= 0.0) ? 0.0 : std::min(std::fabs(lo_), std::fabs(hi_)); }

  constexpr bool contains(double x) const { return lo_ <= x && x <= hi_; }
  constexpr bool containsZero() const { return lo_ <= 0.0 && hi_ >= 0.0; }
  constexpr bool isPoint() const { return lo_ == hi_; }
  /// No NaN bound.
  constexpr bool isValid() const { return lo_ == lo_ && hi_ == hi_; }
  /// Every real in it is > 0 (false for invalid intervals).
  constexpr bool certainlyPositive() const { return lo_ > 0.0; }
  /// Every real in it is < 0.
  constexpr bool certainlyNegative() const { return hi_ < 0.0; }

  // ---- arithmetic --------------------------------------------------------------------------

  friend Interval operator+(const Interval& a) { return a; }
  friend Interval operator-(const Interval& a) { return {-a.hi_, -a.lo_}; }  // exact

  friend Interval operator+(const Interval& a, const Interval& b) {
    return {rounding::down(a.lo_ + b.lo_), rounding::up(a.hi_ + b.hi_)};
  }
  friend Interval operator+(const Interval& a, double b) { return {rounding::down(a.lo_ + b), rounding::up(a.hi_ + b)}; }
  friend Interval operator+(double a, const Interval& b) { return b + a; }

  friend Interval operator-(const Interval& a, const Interval& b) {
    return {rounding::down(a.lo_ - b.hi_), rounding::up(a.hi_ - b.lo_)};
  }
  friend Interval operator-(const Interval& a, double b) { return {rounding::down(a.lo_ - b), rounding::up(a.hi_ - b)}; }
  friend Interval operator-(double a, const Interval& b) { return {rounding::down(a - b.hi_), rounding::up(a - b.lo_)}; }

  friend Interval operator*(const Interval& a, const Interval& b) {
    const double p1 = a.lo_ * b.lo_, p2 = a.lo_ * b.hi_, p3 = a.hi_ * b.lo_, p4 = a.hi_ * b.hi_;
    // NaN here: 0 * inf (or NaN operands): the slow path applies 0 * inf = 0 (IEEE 1788).
    if (std::isnan(p1 + p2 + p3 + p4)) [[unlikely]]
      return multiplyNonFinite(a, b);
    return {rounding::down(std::min(std::min(p1, p2), std::min(p3, p4))),
            rounding::up(std::max(std::max(p1, p2), std::max(p3, p4)))};
  }
  friend Interval operator*(const Interval& a, double b) {
    if (b > 0.0) return {rounding::down(a.lo_ * b), rounding::up(a.hi_ * b)};
    if (b < 0.0) return {rounding::down(a.hi_ * b), rounding::up(a.lo_ * b)};
    if (b == 0.0) return a.isValid() ? Interval(0.0) : invalid();
    return invalid();  // b is NaN
  }
  friend Interval operator*(double a, const Interval& b) { return b * a; }

  /// a / b; entire() when b contains 0 (the quotient is unbounded or undefined there).
  friend Interval operator/(const Interval& a, const Interval& b) {
    if (!a.isValid() || !b.isValid()) return invalid();
    if (b.containsZero()) return entire();
    const double q1 = a.lo_ / b.lo_, q2 = a.lo_ / b.hi_, q3 = a.hi_ / b.lo_, q4 = a.hi_ / b.hi_;
    if (std::isnan(q1 + q2 + q3 + q4)) [[unlikely]]
      return entire();  // inf / inf: unbounded
    return {rounding::down(std::min(std::min(q1, q2), std::min(q3, q4))),
            rounding::up(std::max(std::max(q1, q2), std::max(q3, q4)))};
  }
  friend Interval operator/(const Interval& a, double b) {
    if (b > 0.0) return {rounding::down(a.lo_ / b), rounding::up(a.hi_ / b)};
    if (b < 0.0) return {rounding::down(a.hi_ / b), rounding::up(a.lo_ / b)};
    return a.isValid() && b == 0.0 ? entire() : invalid();
  }
  friend Interval operator/(double a, const Interval& b) { return Interval(a) / b; }

  Interval& operator+=(const Interval& b) { return *this = *this + b; }
  Interval& operator+=(double b) { return *this = *this + b; }
  Interval& operator-=(const Interval& b) { return *this = *this - b; }
  Interval& operator-=(double b) { return *this = *this - b; }
  Interval& operator*=(const Interval& b) { return *this = *this * b; }
  Interval& operator*=(double b) { return *this = *this * b; }
  Interval& operator/=(const Interval& b) { return *this = *this / b; }
  Interval& operator/=(double b) { return *this = *this / b; }

  friend std::ostream& operator<<(std::ostream& os, const Interval& a) {
    return os << "[" << a.lo_ << ", " << a.hi_ << "]";
  }

 private:
  static Interval multiplyNonFinite(const Interval& a, const Interval& b);

  double lo_ = 0.0, hi_ = 0.0;
};

inline Interval Interval::multiplyNonFinite(const Interval& a, const Interval& b) {
  if (!a.isValid() || !b.isValid()) return invalid();
  auto product = [](double x, double y) {
    const double p = x * y;
    return p != p ? 0.0 : p;  // 0 * inf of two valid bounds
  };
  const double p1 = product(a.lo_, b.lo_), p2 = product(a.lo_, b.hi_), p3 = product(a.hi_, b.lo_),
               p4 = product(a.hi_, b.hi_);
  return {rounding::down(std::min(std::min(p1, p2), std::min(p3, p4))),
          rounding::up(std::max(std::max(p1, p2), std::max(p3, p4)))};
}

/// The smallest interval containing both (NaN-propagating).
inline Interval hull(const Interval& a, const Interval& b) {
  if (!a.isValid() || !b.isValid()) return Interval::invalid();
  return {std::min(a.lower(), b.lower()), std::max(a.upper(), b.upper())};
}
/// The intersection; the caller guarantees it is not empty (used for clamping known ranges).
inline Interval intersect(const Interval& a, const Interval& b) {
  if (!a.isValid() || !b.isValid()) return Interval::invalid();
  return {std::max(a.lower(), b.lower()), std::min(a.upper(), b.upper())};
}

/// x^2, tighter than x * x when x contains 0 (the square is >= 0).
inline Interval square(const Interval& x) {
  const double a = x.lower() * x.lower(), b = x.upper() * x.upper();
  if (!x.isValid()) return Interval::invalid();
  if (x.lower() >= 0.0) return {rounding::down(a), rounding::up(b)};
  if (x.upper() <= 0.0) return {rounding::down(b), rounding::up(a)};
  return {0.0, rounding::up(std::max(a, b))};
}

/// |x|.
inline Interval abs(const Interval& x) {
  if (!x.isValid()) return Interval::invalid();
  if (x.lower() >= 0.0) return x;
  if (x.upper() <= 0.0) return -x;
  return {0.0, x.mag()};
}

/// sqrt over the part of x in the domain [0, inf): a negative lower bound is clamped to 0 (the
/// callers take roots of quantities that are >= 0 as real numbers, e.g. |f_t|^2, whose enclosure
/// may dip below 0); an interval entirely below 0 is invalid.
inline Interval sqrt(const Interval& x) {
  if (!x.isValid() || x.upper() < 0.0) return Interval::invalid();
  const double lo = x.lower() <= 0.0 ? 0.0 : std::max(0.0, rounding::down(std::sqrt(x.lower())));
  return {lo, rounding::up(std::sqrt(x.upper()))};
}

/// sin and cos together (interval.cpp): own Taylor series with a Lagrange remainder after a
/// rigorous reduction by pi/2, extrema added where the interval contains them. Arguments with
/// |x| > 1e9 or wider than 6 get [-1, 1].
void scalarSinCos(const Interval& x, Interval& s, Interval& c);
Interval sin(const Interval& x);
Interval cos(const Interval& x);

/// An enclosure of pi.
Interval piInterval();

// ---- Cauchy products of interval coefficient arrays (the products of Jet<K, Interval>) --------
// jet.hpp's operator* and square call cauchyProduct / cauchySquare unqualified; these overloads
// (more specialized than jet.hpp's generic loops) are found by ADL. Each coefficient
// c_k = sum_{i<=k} a_i b_{k-i} is computed in midpoint-radius form, in round-to-nearest, with the
// rounding errors bounded once per coefficient instead of per operation (about 1.5x fewer flops
// and no four-product min / max per term). With u = 2^-53, eta = 2^-1075 (underflow), n = k + 1:
//  - a_i is in m_i +- r_i with m_i = RN(lo/2 + hi/2) (any double) and r_i the computed
//    max(hi - m_i, m_i - lo): the exact maximum is <= r_i / (1 - u) (a subtraction underflows exactly).
//  - a_i b_j - m_i n_j = m_i (b_j - n_j) + (a_i - m_i) b_j, so the exact c_k lies in M +- R with
//    M = sum m_i n_j, R = sum (|m_i| s_j + r_i (|n_j| + s_j)) (exact reals of the exact radii).
//  - M computed, m: |m - M| <= gamma_n S + n eta, S = sum |m_i| |n_j|, gamma_n = n u / (1 - n u) <=
//    (n + 1) u (Higham, Accuracy and Stability, 2nd ed., eq. (3.5); with or without FMA contraction).
//  - R, S computed from non-negative doubles, each term at most 4 roundings deep plus n - 1
//    additions, and the radii's own (1 - u)^-1 twice: R <= R^ (1 + (n + 10) u) + 3 n eta,
//    S <= S^ (1 + (n + 1) u) + n eta.
//  - T = RN(RN(R^ c1 + S^ c2) + 2^-1060) with c1 = 1 + 2 (n + 13) u, c2 = 2 (n + 6) u (any
//    contraction: at most 2 roundings of non-negative terms) satisfies T (1 - u) >= R + gamma_n S +
//    u |m| + 6 n eta, so RN(m - T) <= M - R and RN(m + T) >= M + R (the final rounding, u |m - T|
//    <= u (|m| + T), is included: no rounding::down / up needed).
// Against the inf-sup product the radius of one term is at most 1.5 times as wide (Rump 1999;
// equal when one factor is a point): nothing on the point expansions (radii ~1e-16 relative),
// little on the hull ones. Non-finite inputs or results (inf bounds, overflow, NaN) fall back to
// the inf-sup loop, which handles them.
namespace detail {
/// m +- r / (1 - u) encloses x; |m| too.
struct MidRad {
  double m, abs_m, r;
};
inline MidRad midRad(const Interval& x) {
  const double m = 0.5 * x.lower() + 0.5 * x.upper();
  return {m, std::fabs(m), std::max(x.upper() - m, m - x.lower())};
}
/// The enclosure m -+ T of c_k from the computed sums of its n terms (see above); `check`
/// accumulates T + |m| to detect a non-finite result.
inline Interval midRadCoefficient(double m, double s, double rad, std::size_t n, double& check) {
  const double nd = static_cast<double>(n);
  const double t = (rad * (1.0 + (nd + 13.0) * 0x1p-52) + s * ((nd + 6.0) * 0x1p-52)) + 0x1p-1060;
  check += t + std::fabs(m);
  return {m - t, m + t};
}
}  // namespace detail

template <std::size_t N>
void cauchyProduct(const std::array<Interval, N>& a, const std::array<Interval, N>& b, std::array<Interval, N>& out) {
  detail::MidRad x[N], y[N];
  double y_mag[N];  // |n_j| + s_j
  for (std::size_t i = 0; i < N; ++i) {
    x[i] = detail::midRad(a[i]);
    y[i] = detail::midRad(b[i]);
    y_mag[i] = y[i].abs_m + y[i].r;
  }
  double check = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    double m = 0.0, s = 0.0, rad = 0.0;
    for (std::size_t i = 0; i <= k; ++i) {
      m += x[i].m * y[k - i].m;
      s += x[i].abs_m * y[k - i].abs_m;
      rad += x[i].abs_m * y[k - i].r + x[i].r * y_mag[k - i];
    }
    out[k] = detail::midRadCoefficient(m, s, rad, k + 1, check);
  }
  if (std::isfinite(check)) [[likely]]
    return;
  for (std::size_t k = 0; k < N; ++k) {  // inf-sup fallback
    Interval c(0.0);
    for (std::size_t i = 0; i <= k; ++i) c += a[i] * b[k - i];
    out[k] = c;
  }
}

template <std::size_t N>
void cauchySquare(const std::array<Interval, N>& a, std::array<Interval, N>& out) {
  detail::MidRad x[N];
  double x_mag[N];
  for (std::size_t i = 0; i < N; ++i) {
    x[i] = detail::midRad(a[i]);
    x_mag[i] = x[i].abs_m + x[i].r;
  }
  double check = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    // The symmetric half doubled (exact) plus the middle term: no deeper than the full sum, so
    // the same bound holds with n = k + 1.
    double m = 0.0, s = 0.0, rad = 0.0;
    for (std::size_t i = 0; 2 * i < k; ++i) {
      m += x[i].m * x[k - i].m;
      s += x[i].abs_m * x[k - i].abs_m;
      rad += x[i].abs_m * x[k - i].r + x[i].r * x_mag[k - i];
    }
    m *= 2.0;
    s *= 2.0;
    rad *= 2.0;
    if (k % 2 == 0) {
      const detail::MidRad& h = x[k / 2];
      m += h.m * h.m;
      s += h.abs_m * h.abs_m;
      rad += h.abs_m * h.r + h.r * x_mag[k / 2];
    }
    out[k] = detail::midRadCoefficient(m, s, rad, k + 1, check);
  }
  if (std::isfinite(check)) [[likely]]
    return;
  for (std::size_t k = 0; k < N; ++k) {  // inf-sup fallback
    Interval c(0.0);
    for (std::size_t i = 0; 2 * i < k; ++i) c += a[i] * a[k - i];
    c *= 2.0;
    if (k % 2 == 0) c += square(a[k / 2]);
    out[k] = c;
  }
}

/// Hooks of the jet functions (taylor/jet.hpp) and of Eigen.
inline bool isExactZero(const Interval& x) { return x.lower() == 0.0 && x.upper() == 0.0; }
inline bool isfinite(const Interval& x) { return std::isfinite(x.lower()) && std::isfinite(x.upper()); }
inline bool isnan(const Interval& x) { return !x.isValid(); }
inline bool isinf(const Interval& x) { return std::isinf(x.lower()) || std::isinf(x.upper()); }

}  // namespace contacto

namespace Eigen {
/// Intervals in Eigen matrices (costs: 2 doubles, ~4 flops per add, ~16 per multiply).
template <>
struct NumTraits<contacto::Interval> : GenericNumTraits<double> {
  using Real = contacto::Interval;
  using NonInteger = contacto::Interval;
  using Nested = contacto::Interval;
  using Literal = contacto::Interval;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 4,
    MulCost = 16
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline Real infinity() { return Real(std::numeric_limits<double>::infinity()); }
  static inline Real quiet_NaN() { return contacto::Interval::invalid(); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
  static inline int digits() { return NumTraits<double>::digits(); }
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<contacto::Interval, double, BinaryOp> {
  using ReturnType = contacto::Interval;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, contacto::Interval, BinaryOp> {
  using ReturnType = contacto::Interval;
};
}  // namespace Eigen
