#pragma once
/// \file
/// First-order Taylor models in one variable, for the certificate's hull expansions
/// (docs/certificate.md, "Where the bounds are loose"): a quantity x(d) for every d in
/// [-h, h] (d = t* - t_mid, the expansion point's offset) is enclosed as
///     x(d) in x0 + x1 d + r        (x0, x1, r intervals; the set over all d in [-h, h]).
/// A natural interval extension forgets that every intermediate quantity depends on the same d
/// (the wrapping effect); carrying the linear part keeps that dependence to first order through
/// the whole kinematic chain, and only the second-order terms go into r.
/// Rules (each rigorous for all d in [-h, h], D = [-h, h], D2 = [0, h^2], E = x1 D + r):
///   x y = x0 y0 + (x0 y1 + x1 y0) d + [x1 y1 D2 + (x0 + x1 D) r_y + (y0 + y1 D) r_x + r_x r_y]   (exact identity)
///   1 / y = 1 / y0 - y1 / y0^2 d + [-r_y / y0^2 + E^2 / (y0^2 Y)]     (Y = y0 + E, 0 not in Y)
///   sqrt y = sqrt y0 + y1 / (2 sqrt y0) d + [r_y / (2 sqrt y0) - E^2 / (8 H^(3/2))]   (H = hull(y0, Y) > 0)
///   sin(x0 + e) = sin x0 + cos x0 e - sin(xi) e^2 / 2, cos likewise: remainder within [-1, 1] E^2 / 2.
/// x0 itself is an interval (an enclosure of the value at d = 0). A constant has h = 0; binary
/// operations take the larger h (all variable operands share one domain).
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "contacto/taylor/interval.hpp"

namespace contacto {

class LinearTaylorModel {
 public:
  LinearTaylorModel() = default;
  LinearTaylorModel(double x) : x0_(x) {}  // NOLINT(google-explicit-constructor)
  LinearTaylorModel(const Interval& x) : x0_(x) {}  // NOLINT(google-explicit-constructor)
  LinearTaylorModel(const Interval& x0, const Interval& x1, const Interval& r, double h)
      : x0_(x0), x1_(x1), r_(r), h_(h) {}

  const Interval& value() const { return x0_; }   ///< x0
  const Interval& slope() const { return x1_; }   ///< x1
  const Interval& remainder() const { return r_; }
  double halfWidth() const { return h_; }
  Interval domain() const { return Interval(-h_, h_); }
  /// The enclosure of x(d) over the whole domain.
  Interval range() const { return x0_ + x1_ * domain() + r_; }

  friend LinearTaylorModel operator+(const LinearTaylorModel& a) { return a; }
  friend LinearTaylorModel operator-(const LinearTaylorModel& a) { return {-a.x0_, -a.x1_, -a.r_, a.h_}; }
  friend LinearTaylorModel operator+(const LinearTaylorModel& a, const LinearTaylorModel& b) {
    return {a.x0_ + b.x0_, a.x1_ + b.x1_, a.r_ + b.r_, std::max(a.h_, b.h_)};
  }
  friend LinearTaylorModel operator-(const LinearTaylorModel& a, const LinearTaylorModel& b) {
    return {a.x0_ - b.x0_, a.x1_ - b.x1_, a.r_ - b.r_, std::max(a.h_, b.h_)};
  }
  friend LinearTaylorModel operator*(const LinearTaylorModel& a, const LinearTaylorModel& b) {
    const double h = std::max(a.h_, b.h_);
    const Interval D(-h, h), D2(0.0, rounding::up(h * h));
    // (a0 + a1 d + ra)(b0 + b1 d + rb), expanded exactly.
    const Interval r = a.x1_ * b.x1_ * D2 + (a.x0_ + a.x1_ * D) * b.r_ + (b.x0_ + b.x1_ * D) * a.r_ + a.r_ * b.r_;
    return {a.x0_ * b.x0_, a.x0_ * b.x1_ + a.x1_ * b.x0_, r, h};
  }
  friend LinearTaylorModel operator/(const LinearTaylorModel& a, const LinearTaylorModel& b) { return a * inverse(b); }
  // With a double (the model's constants: masses, inertias, axes): no promotion to a model.
  friend LinearTaylorModel operator+(const LinearTaylorModel& a, double b) { return {a.x0_ + b, a.x1_, a.r_, a.h_}; }
  friend LinearTaylorModel operator+(double a, const LinearTaylorModel& b) { return b + a; }
  friend LinearTaylorModel operator-(const LinearTaylorModel& a, double b) { return {a.x0_ - b, a.x1_, a.r_, a.h_}; }
  friend LinearTaylorModel operator-(double a, const LinearTaylorModel& b) { return {a - b.x0_, -b.x1_, -b.r_, b.h_}; }
  friend LinearTaylorModel operator*(const LinearTaylorModel& a, double b) { return {a.x0_ * b, a.x1_ * b, a.r_ * b, a.h_}; }
  friend LinearTaylorModel operator*(double a, const LinearTaylorModel& b) { return b * a; }
  friend LinearTaylorModel operator/(const LinearTaylorModel& a, double b) { return {a.x0_ / b, a.x1_ / b, a.r_ / b, a.h_}; }

  friend LinearTaylorModel inverse(const LinearTaylorModel& y) {
    const Interval D = y.domain();
    const Interval E = y.x1_ * D + y.r_;
    const Interval Y = y.x0_ + E;
    if (Y.containsZero() || y.x0_.containsZero()) return entireModel(y.h_);
    const Interval y02 = square(y.x0_);
    const Interval r = -y.r_ / y02 + square(E) / (y02 * Y);
    return {Interval(1.0) / y.x0_, -y.x1_ / y02, r, y.h_};
  }
  friend LinearTaylorModel sqrt(const LinearTaylorModel& y) {
    const Interval D = y.domain();
    const Interval E = y.x1_ * D + y.r_;
    const Interval Y = y.x0_ + E;
    if (!(Y.lower() > 0.0) || !(y.x0_.lower() > 0.0)) {
      // Not smooth (or not provably): only the range survives, as a constant with remainder.
      const Interval s = contacto::sqrt(Y);
      return {Interval(s.mid()), Interval(0.0), s - s.mid(), y.h_};
    }
    const Interval s0 = contacto::sqrt(y.x0_);
    // The Lagrange point lies between y0 and y0 + e: in the hull of X0 and Y.
    const Interval H(std::min(Y.lower(), y.x0_.lower()), std::max(Y.upper(), y.x0_.upper()));
    const Interval r = y.r_ / (s0 * 2.0) - square(E) / (H * contacto::sqrt(H) * 8.0);
    return {s0, y.x1_ / (s0 * 2.0), r, y.h_};
  }
  friend void scalarSinCos(const LinearTaylorModel& x, LinearTaylorModel& s, LinearTaylorModel& c) {
    Interval s0, c0;
    scalarSinCos(x.x0_, s0, c0);
    const Interval E = x.x1_ * x.domain() + x.r_;
    const Interval second = Interval(-1.0, 1.0) * square(E) * 0.5;
    s = LinearTaylorModel(s0, c0 * x.x1_, c0 * x.r_ + second, x.h_);
    c = LinearTaylorModel(c0, -s0 * x.x1_, -s0 * x.r_ + second, x.h_);
  }
  friend LinearTaylorModel sin(const LinearTaylorModel& x) {
    LinearTaylorModel s, c;
    scalarSinCos(x, s, c);
    return s;
  }
  friend LinearTaylorModel cos(const LinearTaylorModel& x) {
    LinearTaylorModel s, c;
    scalarSinCos(x, s, c);
    return c;
  }

  LinearTaylorModel& operator+=(const LinearTaylorModel& b) { return *this = *this + b; }
  LinearTaylorModel& operator-=(const LinearTaylorModel& b) { return *this = *this - b; }
  LinearTaylorModel& operator*=(const LinearTaylorModel& b) { return *this = *this * b; }
  LinearTaylorModel& operator/=(const LinearTaylorModel& b) { return *this = *this / b; }
  LinearTaylorModel& operator+=(double b) { return *this = *this + b; }
  LinearTaylorModel& operator-=(double b) { return *this = *this - b; }
  LinearTaylorModel& operator*=(double b) { return *this = *this * b; }
  LinearTaylorModel& operator/=(double b) { return *this = *this / b; }

 private:
  static LinearTaylorModel entireModel(double h) { return {Interval::entire(), Interval(0.0), Interval::entire(), h}; }
  static Interval square(const Interval& x) { return contacto::square(x); }

  Interval x0_{0.0}, x1_{0.0}, r_{0.0};
  double h_ = 0.0;
};

/// Exactly the constant 0 (jet.hpp's singular-branch tests).
inline bool isExactZero(const LinearTaylorModel& x) {
  const auto zero = [](const Interval& i) { return i.lower() == 0.0 && i.upper() == 0.0; };
  return zero(x.value()) && zero(x.slope()) && zero(x.remainder());
}

inline bool isfinite(const LinearTaylorModel& x) {
  return std::isfinite(x.value().lower()) && std::isfinite(x.value().upper()) && std::isfinite(x.slope().lower()) &&
         std::isfinite(x.slope().upper()) && std::isfinite(x.remainder().lower()) && std::isfinite(x.remainder().upper());
}

}  // namespace contacto

namespace Eigen {
template <>
struct NumTraits<contacto::LinearTaylorModel> : GenericNumTraits<double> {
  using Real = contacto::LinearTaylorModel;
  using NonInteger = contacto::LinearTaylorModel;
  using Nested = contacto::LinearTaylorModel;
  using Literal = contacto::LinearTaylorModel;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 7, AddCost = 12, MulCost = 80 };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline Real infinity() { return Real(std::numeric_limits<double>::infinity()); }
  static inline Real quiet_NaN() { return Real(contacto::Interval::invalid()); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
  static inline int digits() { return NumTraits<double>::digits(); }
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<contacto::LinearTaylorModel, double, BinaryOp> {
  using ReturnType = contacto::LinearTaylorModel;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, contacto::LinearTaylorModel, BinaryOp> {
  using ReturnType = contacto::LinearTaylorModel;
};
}  // namespace Eigen
