#pragma once
/// \file
/// Truncated Taylor series scalar ("jet") of compile-time order K.
///
/// A `Jet<K>` holds the coefficients c_0..c_K of sum_j c_j tau^j, tau = t - t_mid (the
/// expansion variable of the paper's Sec. IV: every time function g(x, t) on an interval is
/// replaced by its order-K Taylor polynomial around the interval midpoint). Arithmetic on jets
/// is arithmetic on power series truncated after tau^K, so running the double-precision
/// kinematics code on jets yields the Taylor coefficients of its result exactly (up to
/// rounding) — this is how the model layer expands d_f(t) and the contact points p_k(t).
///
/// All operations are the classical O(K^2) power-series recurrences (Knuth TAOCP vol. 2,
/// 4.7; Griewank & Walther, "Evaluating derivatives", ch. 13) on std::array storage:
/// nothing allocates, so jets may live in Eigen fixed-size matrices inside IPOPT callbacks.
///
/// Conventions at singular points (documented, tested):
/// - division by a jet with c_0 == 0 follows IEEE: coefficients become +-inf / NaN;
/// - sqrt, log, pow with c_0 == 0 (non-integer exponent), asin / acos at |c_0| == 1: c_0 is the
///   double function's value, higher coefficients are inf / NaN (the series does not exist),
///   except for a constant argument (sqrt of the zero series is zero; asin(+-1) is +-pi/2);
/// - abs(x) is x or -x according to the sign of c_0 (c_0 == 0 -> x): the expansion of |x| on the
///   side where it is smooth.
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <ostream>
#include <type_traits>

#include <Eigen/Core>

namespace contacto {

/// Truncated Taylor series sum_{j=0..K} c_j tau^j of compile-time order K.
template <int K>
class Jet {
  static_assert(K >= 0, "Jet<K>: the order K must be >= 0");

 public:
  /// Expansion order (highest power of tau kept).
  static constexpr int order = K;
  using Coefficients = std::array<double, K + 1>;

  /// The zero series.
  constexpr Jet() : c_{} {}
  /// The constant series c_0 = constant (implicit: doubles mix freely with jets).
  constexpr Jet(double constant) : c_{} { c_[0] = constant; }  // NOLINT(google-explicit-constructor)
  /// A series from its coefficients c_0..c_K.
  constexpr explicit Jet(const Coefficients& coefficients) : c_(coefficients) {}

  /// The expansion variable scaled: value + slope * tau (slope is dropped when K == 0).
  static constexpr Jet variable(double value, double slope = 1.0) {
    Jet r(value);
    if constexpr (K >= 1) r.c_[1] = slope;
    return r;
  }

  /// Coefficient of tau^j, 0 <= j <= K.
  constexpr double& operator[](int j) {
    assert(j >= 0 && j <= K);
    return c_[j];
  }
  constexpr const double& operator[](int j) const {
    assert(j >= 0 && j <= K);
    return c_[j];
  }
  constexpr const Coefficients& coeffs() const { return c_; }
  constexpr Coefficients& coeffs() { return c_; }

  /// c_0: the value at tau = 0 (the interval midpoint).
  constexpr double value() const { return c_[0]; }

  /// The truncated series evaluated at tau (Horner).
  constexpr double eval(double tau) const {
    double r = c_[K];
    for (int j = K - 1; j >= 0; --j) r = r * tau + c_[j];
    return r;
  }

  // ---- arithmetic (hidden friends: found by ADL, doubles convert on either side) -----------

  friend constexpr Jet operator+(const Jet& a) { return a; }
  friend constexpr Jet operator-(const Jet& a) {
    Jet r;
    for (int j = 0; j <= K; ++j) r.c_[j] = -a.c_[j];
    return r;
  }

  friend constexpr Jet operator+(const Jet& a, const Jet& b) {
    Jet r;
    for (int j = 0; j <= K; ++j) r.c_[j] = a.c_[j] + b.c_[j];
    return r;
  }
  friend constexpr Jet operator+(const Jet& a, double b) {
    Jet r = a;
    r.c_[0] += b;
    return r;
  }
  friend constexpr Jet operator+(double a, const Jet& b) { return b + a; }

  friend constexpr Jet operator-(const Jet& a, const Jet& b) {
    Jet r;
    for (int j = 0; j <= K; ++j) r.c_[j] = a.c_[j] - b.c_[j];
    return r;
  }
  friend constexpr Jet operator-(const Jet& a, double b) {
    Jet r = a;
    r.c_[0] -= b;
    return r;
  }
  friend constexpr Jet operator-(double a, const Jet& b) {
    Jet r = -b;
    r.c_[0] += a;
    return r;
  }

  /// Cauchy product truncated at tau^K: c_k = sum_{i=0..k} a_i b_{k-i}.
  friend constexpr Jet operator*(const Jet& a, const Jet& b) {
    Jet r;
    for (int k = 0; k <= K; ++k) {
      double s = 0.0;
      for (int i = 0; i <= k; ++i) s += a.c_[i] * b.c_[k - i];
      r.c_[k] = s;
    }
    return r;
  }
  friend constexpr Jet operator*(const Jet& a, double b) {
    Jet r;
    for (int j = 0; j <= K; ++j) r.c_[j] = a.c_[j] * b;
    return r;
  }
  friend constexpr Jet operator*(double a, const Jet& b) { return b * a; }

  /// Series division q = a / b from q * b = a: q_k = (a_k - sum_{i=1..k} b_i q_{k-i}) / b_0.
  /// b_0 == 0 gives IEEE inf / NaN coefficients (no exception: hot paths stay branch-free).
  friend constexpr Jet operator/(const Jet& a, const Jet& b) {
    Jet q;
    const double inv = 1.0 / b.c_[0];
    for (int k = 0; k <= K; ++k) {
      double s = a.c_[k];
      for (int i = 1; i <= k; ++i) s -= b.c_[i] * q.c_[k - i];
      q.c_[k] = s * inv;
    }
    return q;
  }
  friend constexpr Jet operator/(const Jet& a, double b) {
    Jet r;
    for (int j = 0; j <= K; ++j) r.c_[j] = a.c_[j] / b;
    return r;
  }
  friend constexpr Jet operator/(double a, const Jet& b) {
    // Reciprocal series: q_0 = a / b_0, q_k = -(sum_{i=1..k} b_i q_{k-i}) / b_0.
    Jet q;
    const double inv = 1.0 / b.c_[0];
    q.c_[0] = a * inv;
    for (int k = 1; k <= K; ++k) {
      double s = 0.0;
      for (int i = 1; i <= k; ++i) s -= b.c_[i] * q.c_[k - i];
      q.c_[k] = s * inv;
    }
    return q;
  }

  constexpr Jet& operator+=(const Jet& b) {
    for (int j = 0; j <= K; ++j) c_[j] += b.c_[j];
    return *this;
  }
  constexpr Jet& operator+=(double b) {
    c_[0] += b;
    return *this;
  }
  constexpr Jet& operator-=(const Jet& b) {
    for (int j = 0; j <= K; ++j) c_[j] -= b.c_[j];
    return *this;
  }
  constexpr Jet& operator-=(double b) {
    c_[0] -= b;
    return *this;
  }
  constexpr Jet& operator*=(const Jet& b) { return *this = *this * b; }
  constexpr Jet& operator*=(double b) {
    for (int j = 0; j <= K; ++j) c_[j] *= b;
    return *this;
  }
  constexpr Jet& operator/=(const Jet& b) { return *this = *this / b; }
  constexpr Jet& operator/=(double b) {
    for (int j = 0; j <= K; ++j) c_[j] /= b;
    return *this;
  }

  // ---- comparisons: on c_0 only ------------------------------------------------------------
  // Why c_0 only: branches in scalar-generic code (Eigen's pivot search in LU/QR, `if (x < 0)`
  // in kinematics, max/min) must take the same path as the double code evaluated at the
  // interval midpoint, so that the jet is the Taylor expansion of the branch actually taken
  // there. Comparing whole series (lexicographically or otherwise) would not mean anything for
  // these callers. Consequence: a == b does NOT mean the series are equal; compare coeffs().

  friend constexpr bool operator<(const Jet& a, const Jet& b) { return a.c_[0] < b.c_[0]; }
  friend constexpr bool operator>(const Jet& a, const Jet& b) { return a.c_[0] > b.c_[0]; }
  friend constexpr bool operator<=(const Jet& a, const Jet& b) { return a.c_[0] <= b.c_[0]; }
  friend constexpr bool operator>=(const Jet& a, const Jet& b) { return a.c_[0] >= b.c_[0]; }
  friend constexpr bool operator==(const Jet& a, const Jet& b) { return a.c_[0] == b.c_[0]; }
  friend constexpr bool operator!=(const Jet& a, const Jet& b) { return a.c_[0] != b.c_[0]; }
  friend constexpr bool operator<(const Jet& a, double b) { return a.c_[0] < b; }
  friend constexpr bool operator>(const Jet& a, double b) { return a.c_[0] > b; }
  friend constexpr bool operator<=(const Jet& a, double b) { return a.c_[0] <= b; }
  friend constexpr bool operator>=(const Jet& a, double b) { return a.c_[0] >= b; }
  friend constexpr bool operator==(const Jet& a, double b) { return a.c_[0] == b; }
  friend constexpr bool operator!=(const Jet& a, double b) { return a.c_[0] != b; }
  friend constexpr bool operator<(double a, const Jet& b) { return a < b.c_[0]; }
  friend constexpr bool operator>(double a, const Jet& b) { return a > b.c_[0]; }
  friend constexpr bool operator<=(double a, const Jet& b) { return a <= b.c_[0]; }
  friend constexpr bool operator>=(double a, const Jet& b) { return a >= b.c_[0]; }
  friend constexpr bool operator==(double a, const Jet& b) { return a == b.c_[0]; }
  friend constexpr bool operator!=(double a, const Jet& b) { return a != b.c_[0]; }

  friend std::ostream& operator<<(std::ostream& os, const Jet& a) {
    os << "Jet<" << K << ">[";
    for (int j = 0; j <= K; ++j) os << (j ? ", " : "") << a.c_[j];
    return os << "]";
  }

 private:
  Coefficients c_;
};

/// Type trait: true for Jet<K>.
template <class T>
struct IsJet : std::false_type {};
template <int K>
struct IsJet<Jet<K>> : std::true_type {};

// ---- order changes ---------------------------------------------------------------------------

/// Time derivative d/dt = d/dtau: (j+1) c_{j+1} for j = 0..K-1; one order is lost.
template <int K>
constexpr Jet<K - 1> derivative(const Jet<K>& x) {
  static_assert(K >= 1, "derivative: needs order >= 1");
  Jet<K - 1> r;
  for (int j = 0; j < K; ++j) r[j] = (j + 1) * x[j + 1];
  return r;
}

/// The first M + 1 coefficients (M <= K).
template <int M, int K>
constexpr Jet<M> truncate(const Jet<K>& x) {
  static_assert(M >= 0 && M <= K, "truncate<M>: needs 0 <= M <= K");
  Jet<M> r;
  for (int j = 0; j <= M; ++j) r[j] = x[j];
  return r;
}

/// Value of a scalar at the expansion point: c_0 for a jet, the number itself for a double.
/// Lets scalar-generic code extract a double (e.g. for a check) without knowing the type.
constexpr double valueOf(double x) { return x; }
template <int K>
constexpr double valueOf(const Jet<K>& x) {
  return x.value();
}

namespace detail {
/// All coefficients of tau^1..tau^K are zero (only tested on singular branches).
template <int K>
constexpr bool isConstant(const Jet<K>& x) {
  for (int j = 1; j <= K; ++j)
    if (x[j] != 0.0) return false;
  return true;
}
}  // namespace detail

// ---- elementary functions (free templates, found by ADL next to `using std::sin;`) ---------

template <int K>
constexpr Jet<K> square(const Jet<K>& x) {
  // Symmetric Cauchy product: half the multiplications of x * x.
  Jet<K> r;
  for (int k = 0; k <= K; ++k) {
    double s = 0.0;
    for (int i = 0; 2 * i < k; ++i) s += x[i] * x[k - i];
    s *= 2.0;
    if (k % 2 == 0) s += x[k / 2] * x[k / 2];
    r[k] = s;
  }
  return r;
}

/// s = sin(x), c = cos(x) together (they share the recurrence): with s' = c x', c' = -s x',
/// k s_k = sum_{i=1..k} i x_i c_{k-i} and k c_k = -sum_{i=1..k} i x_i s_{k-i}.
template <int K>
void sincos(const Jet<K>& x, Jet<K>& s, Jet<K>& c) {
  Jet<K> ss, cc;  // local: s or c may alias x
  ss[0] = std::sin(x[0]);
  cc[0] = std::cos(x[0]);
  for (int k = 1; k <= K; ++k) {
    double sk = 0.0, ck = 0.0;
    for (int i = 1; i <= k; ++i) {
      const double ix = i * x[i];
      sk += ix * cc[k - i];
      ck -= ix * ss[k - i];
    }
    ss[k] = sk / k;
    cc[k] = ck / k;
  }
  s = ss;
  c = cc;
}

template <int K>
Jet<K> sin(const Jet<K>& x) {
  Jet<K> s, c;
  sincos(x, s, c);
  return s;
}

template <int K>
Jet<K> cos(const Jet<K>& x) {
  Jet<K> s, c;
  sincos(x, s, c);
  return c;
}

/// t = tan(x) from t' = (1 + t^2) x': with u = 1 + t^2, k t_k = sum_{i=1..k} i x_i u_{k-i}.
template <int K>
Jet<K> tan(const Jet<K>& x) {
  Jet<K> t, u;
  t[0] = std::tan(x[0]);
  u[0] = 1.0 + t[0] * t[0];
  for (int k = 1; k <= K; ++k) {
    double s = 0.0;
    for (int i = 1; i <= k; ++i) s += i * x[i] * u[k - i];
    t[k] = s / k;
    double uk = 0.0;  // u_k = sum_{i=0..k} t_i t_{k-i}, needs t_0..t_k
    for (int i = 0; i <= k; ++i) uk += t[i] * t[k - i];
    u[k] = uk;
  }
  return t;
}

/// r = sqrt(x) from r^2 = x: r_k = (x_k - sum_{i=1..k-1} r_i r_{k-i}) / (2 r_0).
template <int K>
Jet<K> sqrt(const Jet<K>& x) {
  Jet<K> r;
  r[0] = std::sqrt(x[0]);
  // x_0 == 0: the series of sqrt exists only for the zero series (e.g. the norm of a zero
  // vector); keep that one finite, anything else gets the IEEE inf / NaN of 1 / (2 r_0).
  if (x[0] == 0.0 && detail::isConstant(x)) return r;
  const double inv = 1.0 / (2.0 * r[0]);
  for (int k = 1; k <= K; ++k) {
    double s = x[k];
    for (int i = 1; i < k; ++i) s -= r[i] * r[k - i];
    r[k] = s * inv;
  }
  return r;
}

/// e = exp(x) from e' = e x': k e_k = sum_{i=1..k} i x_i e_{k-i}.
template <int K>
Jet<K> exp(const Jet<K>& x) {
  Jet<K> e;
  e[0] = std::exp(x[0]);
  for (int k = 1; k <= K; ++k) {
    double s = 0.0;
    for (int i = 1; i <= k; ++i) s += i * x[i] * e[k - i];
    e[k] = s / k;
  }
  return e;
}

/// l = log(x) from x l' = x': l_k = (x_k - (1/k) sum_{i=1..k-1} i l_i x_{k-i}) / x_0.
template <int K>
Jet<K> log(const Jet<K>& x) {
  Jet<K> l;
  l[0] = std::log(x[0]);
  const double inv = 1.0 / x[0];
  for (int k = 1; k <= K; ++k) {
    double s = 0.0;
    for (int i = 1; i < k; ++i) s += i * l[i] * x[k - i];
    l[k] = (x[k] - s / k) * inv;
  }
  return l;
}

/// x^n for an integer n by repeated squaring (exact also when x_0 == 0, n >= 0).
template <int K>
Jet<K> pow(const Jet<K>& x, int n) {
  if (n < 0) return 1.0 / pow(x, -n);
  Jet<K> result(1.0), base = x;
  while (n > 0) {
    if (n & 1) result *= base;
    n >>= 1;
    if (n > 0) base = square(base);
  }
  return result;
}

/// p = x^a for a real a from x p' = a x' p:
/// k x_0 p_k = sum_{i=1..k} (a i - (k - i)) x_i p_{k-i}.
/// x_0 == 0: an integer a >= 0 is computed exactly by multiplication; otherwise inf / NaN.
template <int K>
Jet<K> pow(const Jet<K>& x, double a) {
  if (x[0] == 0.0 && a >= 0.0 && a == std::floor(a) && a <= 64.0) return pow(x, static_cast<int>(a));
  Jet<K> p;
  p[0] = std::pow(x[0], a);
  const double inv = 1.0 / x[0];
  for (int k = 1; k <= K; ++k) {
    double s = 0.0;
    for (int i = 1; i <= k; ++i) s += (a * i - (k - i)) * x[i] * p[k - i];
    p[k] = s * inv / k;
  }
  return p;
}

/// x^y = exp(y log x) (x_0 > 0).
template <int K>
Jet<K> pow(const Jet<K>& x, const Jet<K>& y) {
  return exp(y * log(x));
}

/// a^y = exp(y log a) (a > 0).
template <int K>
Jet<K> pow(double a, const Jet<K>& y) {
  return exp(y * std::log(a));
}

/// t = atan(x) from (1 + x^2) t' = x': with u = 1 + x^2,
/// k u_0 t_k = k x_k - sum_{j=1..k-1} j t_j u_{k-j}.
template <int K>
Jet<K> atan(const Jet<K>& x) {
  Jet<K> u = square(x);
  u[0] += 1.0;
  Jet<K> t;
  t[0] = std::atan(x[0]);
  const double inv = 1.0 / u[0];
  for (int k = 1; k <= K; ++k) {
    double s = k * x[k];
    for (int j = 1; j < k; ++j) s -= j * t[j] * u[k - j];
    t[k] = s * inv / k;
  }
  return t;
}

/// t = atan2(y, x): c_0 from std::atan2 (right quadrant), higher coefficients from
/// r t' = x y' - y x' with r = x^2 + y^2 (undefined at x_0 = y_0 = 0: NaN).
template <int K>
Jet<K> atan2(const Jet<K>& y, const Jet<K>& x) {
  Jet<K> r = square(x) + square(y);
  Jet<K> t;
  t[0] = std::atan2(y[0], x[0]);
  const double inv = 1.0 / r[0];
  for (int k = 1; k <= K; ++k) {
    // n_{k-1}: coefficient of tau^{k-1} in x y' - y x', where (y')_m = (m+1) y_{m+1}.
    double n = 0.0;
    for (int i = 0; i < k; ++i) n += (k - i) * (x[i] * y[k - i] - y[i] * x[k - i]);
    for (int j = 1; j < k; ++j) n -= j * t[j] * r[k - j];
    t[k] = n * inv / k;
  }
  return t;
}

namespace detail {
/// Coefficients 1..K of asin(x) given w = sqrt(1 - x^2): w s' = x',
/// k w_0 s_k = k x_k - sum_{j=1..k-1} j s_j w_{k-j}.
template <int K>
void asinTail(const Jet<K>& x, Jet<K>& s) {
  Jet<K> w = 1.0 - square(x);
  w = sqrt(w);
  const double inv = 1.0 / w[0];
  for (int k = 1; k <= K; ++k) {
    double acc = k * x[k];
    for (int j = 1; j < k; ++j) acc -= j * s[j] * w[k - j];
    s[k] = acc * inv / k;
  }
}
}  // namespace detail

/// asin(x), |x_0| < 1 (at |x_0| == 1 the higher coefficients are inf / NaN).
template <int K>
Jet<K> asin(const Jet<K>& x) {
  Jet<K> s;
  s[0] = std::asin(x[0]);
  if (std::abs(x[0]) == 1.0 && detail::isConstant(x)) return s;  // a constant is fine at +-1
  detail::asinTail(x, s);
  return s;
}

/// acos(x) = pi/2 - asin(x), with c_0 from std::acos for accuracy near x_0 = 1.
template <int K>
Jet<K> acos(const Jet<K>& x) {
  Jet<K> s;
  if (std::abs(x[0]) == 1.0 && detail::isConstant(x)) return Jet<K>(std::acos(x[0]));
  detail::asinTail(x, s);
  Jet<K> c = -s;
  c[0] = std::acos(x[0]);
  return c;
}

template <int K>
Jet<K> sinh(const Jet<K>& x) {
  const Jet<K> e = exp(x);
  return 0.5 * (e - 1.0 / e);
}
template <int K>
Jet<K> cosh(const Jet<K>& x) {
  const Jet<K> e = exp(x);
  return 0.5 * (e + 1.0 / e);
}
template <int K>
Jet<K> tanh(const Jet<K>& x) {
  // tanh = 1 - 2 / (exp(2x) + 1): no overflow for large negative x.
  return 1.0 - 2.0 / (exp(2.0 * x) + 1.0);
}

/// x or -x according to the sign of c_0 (see the file comment).
template <int K>
Jet<K> abs(const Jet<K>& x) {
  return x[0] < 0.0 ? -x : x;
}
template <int K>
Jet<K> fabs(const Jet<K>& x) {
  return abs(x);
}

/// All coefficients finite.
template <int K>
bool isfinite(const Jet<K>& x) {
  for (int j = 0; j <= K; ++j)
    if (!std::isfinite(x[j])) return false;
  return true;
}
/// Some coefficient is NaN.
template <int K>
bool isnan(const Jet<K>& x) {
  for (int j = 0; j <= K; ++j)
    if (std::isnan(x[j])) return true;
  return false;
}
/// Some coefficient is +-inf.
template <int K>
bool isinf(const Jet<K>& x) {
  for (int j = 0; j <= K; ++j)
    if (std::isinf(x[j])) return true;
  return false;
}

}  // namespace contacto

// ---- Eigen integration --------------------------------------------------------------------------

namespace Eigen {

/// Jets are real, signed, non-integer scalars; costs reflect the O(K) add and O(K^2) multiply.
template <int K>
struct NumTraits<contacto::Jet<K>> : GenericNumTraits<double> {
  using Real = contacto::Jet<K>;
  using NonInteger = contacto::Jet<K>;
  using Nested = contacto::Jet<K>;
  using Literal = contacto::Jet<K>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = K + 1,
    AddCost = K + 1,
    MulCost = (K + 1) * (K + 2) / 2
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline Real infinity() { return Real(std::numeric_limits<double>::infinity()); }
  static inline Real quiet_NaN() { return Real(std::numeric_limits<double>::quiet_NaN()); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
  static inline int digits() { return NumTraits<double>::digits(); }
};

/// Jet op double and double op Jet give a Jet (matrix * 2.0, Matrix3d * jet vector, ...).
template <int K, typename BinaryOp>
struct ScalarBinaryOpTraits<contacto::Jet<K>, double, BinaryOp> {
  using ReturnType = contacto::Jet<K>;
};
template <int K, typename BinaryOp>
struct ScalarBinaryOpTraits<double, contacto::Jet<K>, BinaryOp> {
  using ReturnType = contacto::Jet<K>;
};

}  // namespace Eigen
