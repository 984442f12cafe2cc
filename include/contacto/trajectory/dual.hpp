#pragma once
/// \file
/// Forward-mode dual number with N directions over any value type T (double or Jet<K>):
/// x = v + sum_i d_i eps_i with eps_i eps_j = 0. Running the templated kinematics on
/// Dual<Jet<K>, N> gives the Taylor coefficients of every result together with their derivatives
/// along N seeded directions (the derivative parts are jets too: a direction may vary along the
/// interval, e.g. the basis polynomial of one control point). Nothing allocates.
///
/// This is the straightforward derivative method of TRAJECTORY.md ("forward-mode duals nested in
/// the jets"). It is the reference the analytic derivatives are tested against and the baseline
/// of bench_trajectory; see docs/trajectory.md for the measured costs.
#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

#include "contacto/taylor/jet.hpp"

namespace contacto {

template <class T, int N>
class Dual {
  static_assert(N >= 1, "Dual<T, N>: N >= 1 directions");

 public:
  using Value = T;
  static constexpr int directions = N;

  Dual() : v_(0.0) { d_.fill(T(0.0)); }
  Dual(double c) : v_(c) { d_.fill(T(0.0)); }  // NOLINT(google-explicit-constructor)
  /// A value with zero derivatives (implicit so that jets mix with duals).
  Dual(const T& v)  // NOLINT(google-explicit-constructor)
    requires(!std::is_same_v<T, double>)
      : v_(v) {
    d_.fill(T(0.0));
  }
  Dual(const T& v, int direction, const T& derivative) : v_(v) {
    d_.fill(T(0.0));
    d_[direction] = derivative;
  }

  const T& value() const { return v_; }
  T& value() { return v_; }
  const T& derivative(int i) const { return d_[i]; }
  T& derivative(int i) { return d_[i]; }

  friend Dual operator+(const Dual& a) { return a; }
  friend Dual operator-(const Dual& a) {
    Dual r;
    r.v_ = -a.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = -a.d_[i];
    return r;
  }
  friend Dual operator+(const Dual& a, const Dual& b) {
    Dual r;
    r.v_ = a.v_ + b.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] + b.d_[i];
    return r;
  }
  friend Dual operator-(const Dual& a, const Dual& b) {
    Dual r;
    r.v_ = a.v_ - b.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] - b.d_[i];
    return r;
  }
  friend Dual operator*(const Dual& a, const Dual& b) {
    Dual r;
    r.v_ = a.v_ * b.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = a.v_ * b.d_[i] + a.d_[i] * b.v_;
    return r;
  }
  friend Dual operator+(const Dual& a, double b) {
    Dual r = a;
    r.v_ += b;
    return r;
  }
  friend Dual operator+(double a, const Dual& b) { return b + a; }
  friend Dual operator-(const Dual& a, double b) {
    Dual r = a;
    r.v_ -= b;
    return r;
  }
  friend Dual operator-(double a, const Dual& b) {
    Dual r = -b;
    r.v_ += a;
    return r;
  }
  friend Dual operator*(const Dual& a, double b) {
    Dual r;
    r.v_ = a.v_ * b;
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] * b;
    return r;
  }
  friend Dual operator*(double a, const Dual& b) { return b * a; }
  friend Dual operator/(const Dual& a, double b) { return a * (1.0 / b); }
  Dual& operator+=(const Dual& b) {
    v_ += b.v_;
    for (int i = 0; i < N; ++i) d_[i] += b.d_[i];
    return *this;
  }
  Dual& operator-=(const Dual& b) {
    v_ -= b.v_;
    for (int i = 0; i < N; ++i) d_[i] -= b.d_[i];
    return *this;
  }
  Dual& operator*=(const Dual& b) { return *this = *this * b; }
  Dual& operator*=(double b) { return *this = *this * b; }

  // Comparisons on the value's constant term (as Jet: branches follow the double code).
  friend bool operator<(const Dual& a, const Dual& b) { return valueOf(a.v_) < valueOf(b.v_); }
  friend bool operator>(const Dual& a, const Dual& b) { return valueOf(a.v_) > valueOf(b.v_); }

 private:
  T v_;
  std::array<T, N> d_;
};

template <class T>
struct IsDual : std::false_type {};
template <class T, int N>
struct IsDual<Dual<T, N>> : std::true_type {};

/// sin and cos together: (sin v, cos v) with derivatives cos v d and -sin v d.
template <class T, int N>
void sinCos(const Dual<T, N>& x, Dual<T, N>& s, Dual<T, N>& c) {
  T sv, cv;
  if constexpr (std::is_same_v<T, double>) {
    sv = std::sin(x.value());
    cv = std::cos(x.value());
  } else {
    contacto::sincos(x.value(), sv, cv);
  }
  s = Dual<T, N>(sv);
  c = Dual<T, N>(cv);
  for (int i = 0; i < N; ++i) {
    s.derivative(i) = cv * x.derivative(i);
    c.derivative(i) = -(sv * x.derivative(i));
  }
}

}  // namespace contacto

namespace Eigen {

template <class T, int N>
struct NumTraits<contacto::Dual<T, N>> : GenericNumTraits<double> {
  using Real = contacto::Dual<T, N>;
  using NonInteger = contacto::Dual<T, N>;
  using Nested = contacto::Dual<T, N>;
  using Literal = contacto::Dual<T, N>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = (N + 1) * NumTraits<T>::ReadCost,
    AddCost = (N + 1) * NumTraits<T>::AddCost,
    MulCost = (2 * N + 1) * NumTraits<T>::MulCost
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
};

template <class T, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<contacto::Dual<T, N>, double, BinaryOp> {
  using ReturnType = contacto::Dual<T, N>;
};
template <class T, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, contacto::Dual<T, N>, BinaryOp> {
  using ReturnType = contacto::Dual<T, N>;
};

}  // namespace Eigen
