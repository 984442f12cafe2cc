#pragma once
/// \file
/// Truncated Taylor series scalar ("jet") of compile-time order K and coefficient type T.
///
/// A `Jet<K>` (= `Jet<K, double>`) holds the coefficients c_0..c_K of sum_j c_j tau^j, tau = t - t_mid (the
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
///
/// Coefficient type T (default double): any scalar with +, -, * and / among themselves and with
/// double, and, for the elementary functions, the scalar functions found by ADL (sin, cos, sqrt,
/// ...). `Jet<K, Interval>` (taylor/interval.hpp) runs the same recurrences in outward-rounded
/// interval arithmetic: the coefficients are then rigorous enclosures. Comparisons and abs() look
/// at c_0 and need T's comparisons (not provided for intervals, on purpose: a branch on an
/// interval has no single meaning).
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>
#include <ostream>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

namespace contacto {

template <int K, class T>
class Jet;

/// r_k = sum_{i=0..k} a_i b_{k-i}, k < N (the truncated Cauchy product of two coefficient arrays).
/// The generic loop; interval.hpp overloads it for Interval (one rounding per coefficient).
template <class T, std::size_t N>
constexpr void cauchyProduct(const std::array<T, N>& a, const std::array<T, N>& b, std::array<T, N>& r) {
  for (std::size_t k = 0; k < N; ++k) {
    T s(0.0);
    for (std::size_t i = 0; i <= k; ++i) s += a[i] * b[k - i];
    r[k] = s;
  }
}
/// r_k = sum_{i=0..k} x_i x_{k-i}, k < N, from its symmetric half (half the multiplications).
template <class T, std::size_t N>
constexpr void cauchySquare(const std::array<T, N>& x, std::array<T, N>& r) {
  for (std::size_t k = 0; k < N; ++k) {
    T s(0.0);
    for (std::size_t i = 0; 2 * i < k; ++i) s += x[i] * x[k - i];
    s *= 2.0;
    if (k % 2 == 0) s += x[k / 2] * x[k / 2];
    r[k] = s;
  }
}

namespace detail {
/// A plain number that mixes with a jet of coefficient type T: T itself or an arithmetic type
/// (double, int) converting to T.
template <class U, class T>
concept JetScalar = (std::is_arithmetic_v<U> || std::is_same_v<U, T>) && std::is_convertible_v<U, T>;
}  // namespace detail

/// Truncated Taylor series sum_{j=0..K} c_j tau^j of compile-time order K, coefficients of type T.
template <int K, class T = double>
class Jet {
  static_assert(K >= 0, "Jet<K>: the order K must be >= 0");

 public:
  /// Expansion order (highest power of tau kept).
  static constexpr int order = K;
  using Coefficient = T;
  using Coefficients = std::array<T, K + 1>;

  /// The zero series (T{} must be zero).
  constexpr Jet() : c_{} {}
  /// The constant series c_0 = constant (implicit: numbers mix freely with jets).
  template <class U>
    requires detail::JetScalar<U, T>
  constexpr Jet(const U& constant) : c_{} {  // NOLINT(google-explicit-constructor)
    c_[0] = T(constant);
  }
  /// A series from its coefficients c_0..c_K.
  constexpr explicit Jet(const Coefficients& coefficients) : c_(coefficients) {}

  /// The expansion variable scaled: value + slope * tau (slope is dropped when K == 0).
  static constexpr Jet variable(const T& value, const T& slope = T(1.0)) {
    Jet r(value);
    if constexpr (K >= 1) r.c_[1] = slope;
    return r;
  }

  /// Coefficient of tau^j, 0 <= j <= K.
  constexpr T& operator[](int j) {
    assert(j >= 0 && j <= K);
    return c_[j];
  }
  constexpr const T& operator[](int j) const {
    assert(j >= 0 && j <= K);
    return c_[j];
  }
  constexpr const Coefficients& coeffs() const { return c_; }
  constexpr Coefficients& coeffs() { return c_; }

  /// c_0: the value at tau = 0 (the interval midpoint).
  constexpr const T& value() const { return c_[0]; }

  /// The truncated series evaluated at tau (Horner).
  constexpr T eval(double tau) const {
    T r = c_[K];
    for (int j = K - 1; j >= 0; --j) r = r * tau + c_[j];
    return r;
  }

  // ---- arithmetic (hidden friends: found by ADL; numbers mix on either side) ---------------
  // Mixed jet / number operations are templates over the number type U (double, int, or T):
  // for T = double they compile to exactly the former double overloads.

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
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr Jet operator+(const Jet& a, const U& b) {
    Jet r = a;
    r.c_[0] += b;
    return r;
  }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr Jet operator+(const U& a, const Jet& b) {
    return b + a;
  }

  friend constexpr Jet operator-(const Jet& a, const Jet& b) {
    Jet r;
    for (int j = 0; j <= K; ++j) r.c_[j] = a.c_[j] - b.c_[j];
    return r;
  }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr Jet operator-(const Jet& a, const U& b) {
    Jet r = a;
    r.c_[0] -= b;
    return r;
  }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr Jet operator-(const U& a, const Jet& b) {
    Jet r = -b;
    r.c_[0] += a;
    return r;
  }

  /// Cauchy product truncated at tau^K: c_k = sum_{i=0..k} a_i b_{k-i} (cauchyProduct: a
  /// coefficient type may overload it, e.g. Interval's midpoint-radius form, found by ADL).
  friend constexpr Jet operator*(const Jet& a, const Jet& b) {
    Jet r;
    cauchyProduct(a.c_, b.c_, r.c_);
    return r;
  }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr Jet operator*(const Jet& a, const U& b) {
    Jet r;
    for (int j = 0; j <= K; ++j) r.c_[j] = a.c_[j] * b;
    return r;
  }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr Jet operator*(const U& a, const Jet& b) {
    return b * a;
  }

  /// Series division q = a / b from q * b = a: q_k = (a_k - sum_{i=1..k} b_i q_{k-i}) / b_0.
  /// b_0 == 0 gives IEEE inf / NaN coefficients (no exception: hot paths stay branch-free).
  friend constexpr Jet operator/(const Jet& a, const Jet& b) {
    Jet q;
    const T inv = T(1.0) / b.c_[0];
    for (int k = 0; k <= K; ++k) {
      T s = a.c_[k];
      for (int i = 1; i <= k; ++i) s -= b.c_[i] * q.c_[k - i];
      q.c_[k] = s * inv;
    }
    return q;
  }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr Jet operator/(const Jet& a, const U& b) {
    Jet r;
    for (int j = 0; j <= K; ++j) r.c_[j] = a.c_[j] / b;
    return r;
  }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr Jet operator/(const U& a, const Jet& b) {
    // Reciprocal series: q_0 = a / b_0, q_k = -(sum_{i=1..k} b_i q_{k-i}) / b_0.
    Jet q;
    const T inv = T(1.0) / b.c_[0];
    q.c_[0] = a * inv;
    for (int k = 1; k <= K; ++k) {
      T s(0.0);
      for (int i = 1; i <= k; ++i) s -= b.c_[i] * q.c_[k - i];
      q.c_[k] = s * inv;
    }
    return q;
  }

  constexpr Jet& operator+=(const Jet& b) {
    for (int j = 0; j <= K; ++j) c_[j] += b.c_[j];
    return *this;
  }
  template <class U>
    requires detail::JetScalar<U, T>
  constexpr Jet& operator+=(const U& b) {
    c_[0] += b;
    return *this;
  }
  constexpr Jet& operator-=(const Jet& b) {
    for (int j = 0; j <= K; ++j) c_[j] -= b.c_[j];
    return *this;
  }
  template <class U>
    requires detail::JetScalar<U, T>
  constexpr Jet& operator-=(const U& b) {
    c_[0] -= b;
    return *this;
  }
  constexpr Jet& operator*=(const Jet& b) { return *this = *this * b; }
  template <class U>
    requires detail::JetScalar<U, T>
  constexpr Jet& operator*=(const U& b) {
    for (int j = 0; j <= K; ++j) c_[j] *= b;
    return *this;
  }
  constexpr Jet& operator/=(const Jet& b) { return *this = *this / b; }
  template <class U>
    requires detail::JetScalar<U, T>
  constexpr Jet& operator/=(const U& b) {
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
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator<(const Jet& a, const U& b) { return a.c_[0] < b; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator>(const Jet& a, const U& b) { return a.c_[0] > b; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator<=(const Jet& a, const U& b) { return a.c_[0] <= b; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator>=(const Jet& a, const U& b) { return a.c_[0] >= b; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator==(const Jet& a, const U& b) { return a.c_[0] == b; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator!=(const Jet& a, const U& b) { return a.c_[0] != b; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator<(const U& a, const Jet& b) { return a < b.c_[0]; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator>(const U& a, const Jet& b) { return a > b.c_[0]; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator<=(const U& a, const Jet& b) { return a <= b.c_[0]; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator>=(const U& a, const Jet& b) { return a >= b.c_[0]; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator==(const U& a, const Jet& b) { return a == b.c_[0]; }
  template <class U>
    requires detail::JetScalar<U, T>
  friend constexpr bool operator!=(const U& a, const Jet& b) { return a != b.c_[0]; }

  friend std::ostream& operator<<(std::ostream& os, const Jet& a) {
    os << "Jet<" << K << ">[";
    for (int j = 0; j <= K; ++j) os << (j ? ", " : "") << a.c_[j];
    return os << "]";
  }

 private:
  Coefficients c_;
};

/// Type trait: true for Jet<K, T>.
template <class T>
struct IsJet : std::false_type {};
template <int K, class T>
struct IsJet<Jet<K, T>> : std::true_type {};

// ---- order changes ---------------------------------------------------------------------------

/// Time derivative d/dt = d/dtau: (j+1) c_{j+1} for j = 0..K-1; one order is lost.
template <int K, class T>
constexpr Jet<K - 1, T> derivative(const Jet<K, T>& x) {
  static_assert(K >= 1, "derivative: needs order >= 1");
  Jet<K - 1, T> r;
  for (int j = 0; j < K; ++j) r[j] = (j + 1) * x[j + 1];
  return r;
}

/// The first M + 1 coefficients (M <= K).
template <int M, int K, class T>
constexpr Jet<M, T> truncate(const Jet<K, T>& x) {
  static_assert(M >= 0 && M <= K, "truncate<M>: needs 0 <= M <= K");
  Jet<M, T> r;
  for (int j = 0; j <= M; ++j) r[j] = x[j];
  return r;
}

/// Value of a scalar at the expansion point: c_0 for a jet, the number itself for a double.
/// Lets scalar-generic code extract a double (e.g. for a check) without knowing the type.
constexpr double valueOf(double x) { return x; }
template <int K, class T>
constexpr const T& valueOf(const Jet<K, T>& x) {
  return x.value();
}

/// Exactly zero (the singular-branch tests below; an interval: the point 0).
constexpr bool isExactZero(double x) { return x == 0.0; }
constexpr bool isExactZero(long double x) { return x == 0.0L; }
/// sin and cos of a double together (the coefficient-type hook of sincos for jets).
inline void scalarSinCos(double x, double& s, double& c) {
  s = std::sin(x);
  c = std::cos(x);
}
/// Same in long double (Jet<K, long double>: the higher-precision reference of the interval tests).
inline void scalarSinCos(long double x, long double& s, long double& c) {
  s = std::sin(x);
  c = std::cos(x);
}

namespace detail {
/// All coefficients of tau^1..tau^K are zero (only tested on singular branches).
template <int K, class T>
constexpr bool isConstant(const Jet<K, T>& x) {
  for (int j = 1; j <= K; ++j)
    if (!isExactZero(x[j])) return false;
  return true;
}
}  // namespace detail

// ---- elementary functions (free templates, found by ADL next to `using std::sin;`) ---------
// The coefficient functions (sin, sqrt, ... of c_0) are called unqualified after `using std::f`,
// so that a coefficient type's own overloads (Interval's) are found by ADL.

template <int K, class T>
constexpr Jet<K, T> square(const Jet<K, T>& x) {
  // Symmetric Cauchy product: half the multiplications of x * x.
  Jet<K, T> r;
  cauchySquare(x.coeffs(), r.coeffs());
  return r;
}

/// s = sin(x), c = cos(x) together (they share the recurrence): with s' = c x', c' = -s x',
/// k s_k = sum_{i=1..k} i x_i c_{k-i} and k c_k = -sum_{i=1..k} i x_i s_{k-i}.
template <int K, class T>
void sincos(const Jet<K, T>& x, Jet<K, T>& s, Jet<K, T>& c) {
  Jet<K, T> ss, cc;  // local: s or c may alias x
  scalarSinCos(x[0], ss[0], cc[0]);
  for (int k = 1; k <= K; ++k) {
    T sk(0.0), ck(0.0);
    for (int i = 1; i <= k; ++i) {
      const T ix = i * x[i];
      sk += ix * cc[k - i];
      ck -= ix * ss[k - i];
    }
    ss[k] = sk / k;
    cc[k] = ck / k;
  }
  s = ss;
  c = cc;
}

template <int K, class T>
Jet<K, T> sin(const Jet<K, T>& x) {
  Jet<K, T> s, c;
  sincos(x, s, c);
  return s;
}

template <int K, class T>
Jet<K, T> cos(const Jet<K, T>& x) {
  Jet<K, T> s, c;
  sincos(x, s, c);
  return c;
}

/// t = tan(x) from t' = (1 + t^2) x': with u = 1 + t^2, k t_k = sum_{i=1..k} i x_i u_{k-i}.
template <int K, class T>
Jet<K, T> tan(const Jet<K, T>& x) {
  using std::tan;
  Jet<K, T> t, u;
  t[0] = tan(x[0]);
  u[0] = 1.0 + t[0] * t[0];
  for (int k = 1; k <= K; ++k) {
    T s(0.0);
    for (int i = 1; i <= k; ++i) s += i * x[i] * u[k - i];
    t[k] = s / k;
    T uk(0.0);  // u_k = sum_{i=0..k} t_i t_{k-i}, needs t_0..t_k
    for (int i = 0; i <= k; ++i) uk += t[i] * t[k - i];
    u[k] = uk;
  }
  return t;
}

/// r = sqrt(x) from r^2 = x: r_k = (x_k - sum_{i=1..k-1} r_i r_{k-i}) / (2 r_0).
template <int K, class T>
Jet<K, T> sqrt(const Jet<K, T>& x) {
  using std::sqrt;
  Jet<K, T> r;
  r[0] = sqrt(x[0]);
  // x_0 == 0: the series of sqrt exists only for the zero series (e.g. the norm of a zero
  // vector); keep that one finite, anything else gets the IEEE inf / NaN of 1 / (2 r_0).
  if (isExactZero(x[0]) && detail::isConstant(x)) return r;
  const T inv = 1.0 / (2.0 * r[0]);
  for (int k = 1; k <= K; ++k) {
    T s = x[k];
    for (int i = 1; i < k; ++i) s -= r[i] * r[k - i];
    r[k] = s * inv;
  }
  return r;
}

/// e = exp(x) from e' = e x': k e_k = sum_{i=1..k} i x_i e_{k-i}.
template <int K, class T>
Jet<K, T> exp(const Jet<K, T>& x) {
  using std::exp;
  Jet<K, T> e;
  e[0] = exp(x[0]);
  for (int k = 1; k <= K; ++k) {
    T s(0.0);
    for (int i = 1; i <= k; ++i) s += i * x[i] * e[k - i];
    e[k] = s / k;
  }
  return e;
}

/// l = log(x) from x l' = x': l_k = (x_k - (1/k) sum_{i=1..k-1} i l_i x_{k-i}) / x_0.
template <int K, class T>
Jet<K, T> log(const Jet<K, T>& x) {
  using std::log;
  Jet<K, T> l;
  l[0] = log(x[0]);
  const T inv = 1.0 / x[0];
  for (int k = 1; k <= K; ++k) {
    T s(0.0);
    for (int i = 1; i < k; ++i) s += i * l[i] * x[k - i];
    l[k] = (x[k] - s / k) * inv;
  }
  return l;
}

/// x^n for an integer n by repeated squaring (exact also when x_0 == 0, n >= 0).
template <int K, class T>
Jet<K, T> pow(const Jet<K, T>& x, int n) {
  if (n < 0) return 1.0 / pow(x, -n);
  Jet<K, T> result(1.0), base = x;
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
template <int K, class T>
Jet<K, T> pow(const Jet<K, T>& x, double a) {
  using std::pow;
  if (isExactZero(x[0]) && a >= 0.0 && a == std::floor(a) && a <= 64.0) return pow(x, static_cast<int>(a));
  Jet<K, T> p;
  p[0] = pow(x[0], a);
  const T inv = 1.0 / x[0];
  for (int k = 1; k <= K; ++k) {
    T s(0.0);
    for (int i = 1; i <= k; ++i) s += (a * i - (k - i)) * x[i] * p[k - i];
    p[k] = s * inv / k;
  }
  return p;
}

/// x^y = exp(y log x) (x_0 > 0).
template <int K, class T>
Jet<K, T> pow(const Jet<K, T>& x, const Jet<K, T>& y) {
  return exp(y * log(x));
}

/// a^y = exp(y log a) (a > 0).
template <int K, class T>
Jet<K, T> pow(double a, const Jet<K, T>& y) {
  return exp(y * std::log(a));
}

/// t = atan(x) from (1 + x^2) t' = x': with u = 1 + x^2,
/// k u_0 t_k = k x_k - sum_{j=1..k-1} j t_j u_{k-j}.
template <int K, class T>
Jet<K, T> atan(const Jet<K, T>& x) {
  using std::atan;
  Jet<K, T> u = square(x);
  u[0] += 1.0;
  Jet<K, T> t;
  t[0] = atan(x[0]);
  const T inv = 1.0 / u[0];
  for (int k = 1; k <= K; ++k) {
    T s = k * x[k];
    for (int j = 1; j < k; ++j) s -= j * t[j] * u[k - j];
    t[k] = s * inv / k;
  }
  return t;
}

/// t = atan2(y, x): c_0 from std::atan2 (right quadrant), higher coefficients from
/// r t' = x y' - y x' with r = x^2 + y^2 (undefined at x_0 = y_0 = 0: NaN).
template <int K, class T>
Jet<K, T> atan2(const Jet<K, T>& y, const Jet<K, T>& x) {
  using std::atan2;
  Jet<K, T> r = square(x) + square(y);
  Jet<K, T> t;
  t[0] = atan2(y[0], x[0]);
  const T inv = 1.0 / r[0];
  for (int k = 1; k <= K; ++k) {
    // n_{k-1}: coefficient of tau^{k-1} in x y' - y x', where (y')_m = (m+1) y_{m+1}.
    T n(0.0);
    for (int i = 0; i < k; ++i) n += (k - i) * (x[i] * y[k - i] - y[i] * x[k - i]);
    for (int j = 1; j < k; ++j) n -= j * t[j] * r[k - j];
    t[k] = n * inv / k;
  }
  return t;
}

namespace detail {
/// Coefficients 1..K of asin(x) given w = sqrt(1 - x^2): w s' = x',
/// k w_0 s_k = k x_k - sum_{j=1..k-1} j s_j w_{k-j}.
template <int K, class T>
void asinTail(const Jet<K, T>& x, Jet<K, T>& s) {
  Jet<K, T> w = 1.0 - square(x);
  w = sqrt(w);
  const T inv = 1.0 / w[0];
  for (int k = 1; k <= K; ++k) {
    T acc = k * x[k];
    for (int j = 1; j < k; ++j) acc -= j * s[j] * w[k - j];
    s[k] = acc * inv / k;
  }
}
}  // namespace detail

/// asin(x), |x_0| < 1 (at |x_0| == 1 the higher coefficients are inf / NaN).
template <int K, class T>
Jet<K, T> asin(const Jet<K, T>& x) {
  using std::abs;
  using std::asin;
  Jet<K, T> s;
  s[0] = asin(x[0]);
  if (abs(x[0]) == 1.0 && detail::isConstant(x)) return s;  // a constant is fine at +-1
  detail::asinTail(x, s);
  return s;
}

/// acos(x) = pi/2 - asin(x), with c_0 from std::acos for accuracy near x_0 = 1.
template <int K, class T>
Jet<K, T> acos(const Jet<K, T>& x) {
  using std::abs;
  using std::acos;
  Jet<K, T> s;
  if (abs(x[0]) == 1.0 && detail::isConstant(x)) return Jet<K, T>(acos(x[0]));
  detail::asinTail(x, s);
  Jet<K, T> c = -s;
  c[0] = acos(x[0]);
  return c;
}

template <int K, class T>
Jet<K, T> sinh(const Jet<K, T>& x) {
  const Jet<K, T> e = exp(x);
  return 0.5 * (e - 1.0 / e);
}
template <int K, class T>
Jet<K, T> cosh(const Jet<K, T>& x) {
  const Jet<K, T> e = exp(x);
  return 0.5 * (e + 1.0 / e);
}
template <int K, class T>
Jet<K, T> tanh(const Jet<K, T>& x) {
  // tanh = 1 - 2 / (exp(2x) + 1): no overflow for large negative x.
  return 1.0 - 2.0 / (exp(2.0 * x) + 1.0);
}

/// x or -x according to the sign of c_0 (see the file comment; needs T's comparison).
template <int K, class T>
Jet<K, T> abs(const Jet<K, T>& x) {
  return x[0] < 0.0 ? -x : x;
}
template <int K, class T>
Jet<K, T> fabs(const Jet<K, T>& x) {
  return abs(x);
}

/// All coefficients finite.
template <int K, class T>
bool isfinite(const Jet<K, T>& x) {
  using std::isfinite;
  for (int j = 0; j <= K; ++j)
    if (!isfinite(x[j])) return false;
  return true;
}
/// Some coefficient is NaN.
template <int K, class T>
bool isnan(const Jet<K, T>& x) {
  using std::isnan;
  for (int j = 0; j <= K; ++j)
    if (isnan(x[j])) return true;
  return false;
}
/// Some coefficient is +-inf.
template <int K, class T>
bool isinf(const Jet<K, T>& x) {
  using std::isinf;
  for (int j = 0; j <= K; ++j)
    if (isinf(x[j])) return true;
  return false;
}

}  // namespace contacto

// ---- Eigen integration --------------------------------------------------------------------------

namespace Eigen {

/// Jets are real, signed, non-integer scalars; costs reflect the O(K) add and O(K^2) multiply
/// (in units of the coefficient type's own costs).
template <int K, class T>
struct NumTraits<contacto::Jet<K, T>> : GenericNumTraits<double> {
  using Real = contacto::Jet<K, T>;
  using NonInteger = contacto::Jet<K, T>;
  using Nested = contacto::Jet<K, T>;
  using Literal = contacto::Jet<K, T>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = (K + 1) * NumTraits<T>::ReadCost,
    AddCost = (K + 1) * NumTraits<T>::AddCost,
    MulCost = (K + 1) * (K + 2) / 2 * NumTraits<T>::MulCost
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
template <int K, class T, typename BinaryOp>
struct ScalarBinaryOpTraits<contacto::Jet<K, T>, double, BinaryOp> {
  using ReturnType = contacto::Jet<K, T>;
};
template <int K, class T, typename BinaryOp>
struct ScalarBinaryOpTraits<double, contacto::Jet<K, T>, BinaryOp> {
  using ReturnType = contacto::Jet<K, T>;
};

}  // namespace Eigen
