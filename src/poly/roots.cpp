#include "contacto/poly/roots.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <Eigen/Eigenvalues>

#include "contacto/core/error.hpp"
#include "contacto/poly/checks.hpp"
#include "contacto/poly/polynomial.hpp"

namespace contacto::poly {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

std::span<const double> view(const double* c, int n) { return {c, static_cast<std::size_t>(n) + 1}; }

// Quadratic c2 y^2 + c1 y + c0 (c2 != 0). The root of larger magnitude comes from q, the other
// from c0 / q (Vieta), which avoids the cancellation of (-b +- sqrt(D)) / 2a. A discriminant
// negative only at rounding level is a double root, not a complex pair.
int quadratic(double c0, double c1, double c2, Root* out) {
  const double disc = c1 * c1 - 4.0 * c2 * c0;
  const double tol = 8.0 * kEps * (c1 * c1 + 4.0 * std::abs(c2 * c0));
  if (disc < -tol) {
    out[0] = {-c1 / (2.0 * c2), std::sqrt(-disc) / (2.0 * std::abs(c2))};
    return 1;
  }
  const double s = std::sqrt(std::max(disc, 0.0));
  const double q = -0.5 * (c1 + std::copysign(s, c1));
  if (q == 0.0) {  // c1 = 0 and c0 = 0: double root at 0
    out[0] = {0.0, 0.0};
    out[1] = {0.0, 0.0};
    return 2;
  }
  out[0] = {q / c2, 0.0};
  out[1] = {c0 / q, 0.0};
  return 2;
}

double polishMonicCubic(double a, double b, double c, double x) {
  const double cs[4] = {c, b, a, 1.0};
  return detail::polishRoot(cs, 3, x);
}

// Monic cubic t^3 + a t^2 + b t + c, through the depressed form y^3 + p y + q (t = y - a/3).
int cubicMonic(double a, double b, double c, Root* out) {
  const double a3 = a / 3.0;
  const double p = b - a * a3;
  const double q = c + a3 * (2.0 * a3 * a3 - b);
  const double half_q = 0.5 * q, third_p = p / 3.0;
  const double disc = half_q * half_q + third_p * third_p * third_p;
  if (disc > 0.0) {
    // One real root (Cardano). The larger-magnitude cube root is formed without cancellation and
    // the other from their product -p/3.
    const double A = -std::copysign(std::cbrt(std::abs(half_q) + std::sqrt(disc)), q);
    const double B = (A != 0.0) ? -third_p / A : 0.0;
    const double r = polishMonicCubic(a, b, c, A + B - a3);
    // Deflate to t^2 + e1 t + e0. Forward (b + r e1) is stable when r is the smaller root in
    // magnitude, backward (-c / r) when it is the larger: pick by comparing |r|^2 with |e0|.
    const double e1 = a + r;
    const double e0f = b + r * e1;
    const double e0 = (r != 0.0 && r * r > std::abs(e0f)) ? -c / r : e0f;
    out[0] = {r, 0.0};
    return 1 + quadratic(e0, e1, 1.0, out + 1);
  }
  // Three real roots (possibly multiple): trigonometric form.
  if (p == 0.0) {
    const double r = -a3;
    out[0] = out[1] = out[2] = {r, 0.0};
    return 3;
  }
  const double m = 2.0 * std::sqrt(-third_p);
  const double arg = std::clamp(3.0 * q / (p * m), -1.0, 1.0);
  const double theta = std::acos(arg) / 3.0;
  constexpr double kTwoThirdsPi = 2.0 * std::numbers::pi / 3.0;
  out[0] = {m * std::cos(theta) - a3, 0.0};
  out[1] = {m * std::cos(theta - kTwoThirdsPi) - a3, 0.0};
  out[2] = {m * std::cos(theta + kTwoThirdsPi) - a3, 0.0};
  return 3;
}

// Monic quartic t^4 + a t^3 + b t^2 + c t + d by Ferrari: depressed y^4 + p y^2 + q y + r
// (t = y - a/4) = (y^2 + p/2 + m)^2 - (s y - q/(2s))^2 with s = sqrt(2m) and m the largest root of
// the resolvent m^3 + p m^2 + (p^2/4 - r) m - q^2/8 (always >= 0).
int quarticMonic(double a, double b, double c, double d, Root* out) {
  const double a4 = a / 4.0, a2 = a4 * a4;
  const double p = b - 6.0 * a2;
  const double q = c - 2.0 * a4 * b + 8.0 * a2 * a4;
  const double r = d - a4 * c + a2 * b - 3.0 * a2 * a2;
  Root res[3];
  const int nres = cubicMonic(p, 0.25 * p * p - r, -0.125 * q * q, res);
  double m = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < nres; ++i)
    if (res[i].im == 0.0) m = std::max(m, res[i].re);
  int count = 0;
  if (!(m > 1e-13 * std::max(std::abs(p), std::sqrt(std::abs(r))))) {
    // q ~ 0: biquadratic z^2 + p z + r with z = y^2.
    Root z[2];
    const int nz = quadratic(r, p, 1.0, z);
    if (nz == 1) {  // complex z = al +- i be: y = +-sqrt(z), two conjugate pairs with re = +-gamma
      const double al = z[0].re, be = z[0].im;
      const double gamma = std::sqrt(0.5 * (std::hypot(al, be) + al));
      const double delta = (gamma > 0.0) ? be / (2.0 * gamma) : std::sqrt(0.5 * (std::hypot(al, be) - al));
      out[count++] = {gamma, std::abs(delta)};
      out[count++] = {-gamma, std::abs(delta)};
    } else {
      for (int i = 0; i < 2; ++i) {
        if (z[i].re >= 0.0) {
          const double y = std::sqrt(z[i].re);
          out[count++] = {y, 0.0};
          out[count++] = {-y, 0.0};
        } else {
          out[count++] = {0.0, std::sqrt(-z[i].re)};
        }
      }
    }
  } else {
    const double s = std::sqrt(2.0 * m);
    const double base = 0.5 * p + m, t = q / (2.0 * s);
    count += quadratic(base + t, -s, 1.0, out + count);
    count += quadratic(base - t, s, 1.0, out + count);
  }
  for (int i = 0; i < count; ++i) out[i].re -= a4;
  return count;
}

// Degree >= 5: eigenvalues of the companion matrix, fixed capacity so nothing is allocated.
int companion(const double* c, int n, Root* out) {
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDegree, kMaxDegree>;
  Mat C = Mat::Zero(n, n);
  for (int i = 1; i < n; ++i) C(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) C(i, n - 1) = -c[i] / c[n];
  Eigen::EigenSolver<Mat> es(C, /*computeEigenvectors=*/false);
  int count = 0;
  if (es.info() != Eigen::Success) return 0;
  const auto& ev = es.eigenvalues();
  for (int i = 0; i < n; ++i) {
    const double im = ev[i].imag();
    if (im == 0.0) out[count++] = {ev[i].real(), 0.0};
    else if (im > 0.0) out[count++] = {ev[i].real(), im};
  }
  return count;
}

// |p(x)| at rounding level relative to the terms' magnitudes: x is numerically a root.
bool vanishesToRounding(const double* c, int n, double x) {
  double v = 0.0, bound = 0.0;
  const double ax = std::abs(x);
  for (int i = n; i >= 0; --i) {
    v = v * x + c[i];
    bound = bound * ax + std::abs(c[i]);
  }
  return std::abs(v) <= 32.0 * kEps * bound;
}

}  // namespace

namespace detail {

double polishRoot(const double* c, int n, double x) {
  auto [f, df] = evaluateWithDerivative(view(c, n), x);
  for (int it = 0; it < 6; ++it) {
    if (f == 0.0 || df == 0.0 || !std::isfinite(df)) break;
    const double step = f / df;
    const double xn = x - step;
    const auto [fn, dfn] = evaluateWithDerivative(view(c, n), xn);
    if (!(std::abs(fn) < std::abs(f))) break;
    x = xn;
    f = fn;
    df = dfn;
    if (std::abs(step) <= 4.0 * kEps * std::abs(x)) break;
  }
  return x;
}

int solveRoots(const double* c, int n, Root* out, bool polish) {
  // Effective degree: drop negligible leading coefficients.
  while (n > 0) {
    double lower = 0.0;
    for (int i = 0; i < n; ++i) lower = std::max(lower, std::abs(c[i]));
    if (std::abs(c[n]) > kNegligibleLeading * lower) break;
    --n;
  }
  int count = 0;
  // Exact zero roots.
  int zeros = 0;
  while (zeros < n && c[zeros] == 0.0) ++zeros;
  if (zeros > 0) out[count++] = {0.0, 0.0};
  const double* cc = c + zeros;
  int m = n - zeros;
  Root* o = out + count;
  int k = 0;
  // Far real roots: with a tiny leading coefficient the polynomial is ~ c_{m-1} (x^{m-1} + ...)
  // + c_m x^m, with one root near R0 = -c_{m-1}/c_m far beyond the root scale of the rest. Closed
  // forms (the depressing shift of Cardano/Ferrari) would turn the near roots into an
  // ill-conditioned cluster, so the far root is found by Newton from R0 and divided out from the
  // constant term upwards (backward deflation, stable for the largest root).
  std::array<double, kMaxDegree + 1> defl;
  while (m >= 3 && cc[m - 1] != 0.0) {
    const double R0 = -cc[m - 1] / cc[m];
    double rest = 0.0;
    for (int i = 0; i < m - 1; ++i)
      rest = std::max(rest, std::pow(std::abs(cc[i] / cc[m - 1]), 1.0 / (m - 1 - i)));
    if (!(std::abs(R0) > 100.0 * rest)) break;
    const double R = polishRoot(cc, m, R0);
    o[k++] = {R, 0.0};
    double prev = -cc[0] / R;
    defl[0] = prev;
    for (int i = 1; i < m; ++i) {
      prev = (prev - cc[i]) / R;
      defl[i] = prev;
    }
    cc = defl.data();
    --m;
  }
  o += k;
  count += k;
  k = 0;
  switch (m) {
    case 0: break;
    case 1: o[0] = {-cc[0] / cc[1], 0.0}; k = 1; break;
    case 2: k = quadratic(cc[0], cc[1], cc[2], o); break;
    case 3: k = cubicMonic(cc[2] / cc[3], cc[1] / cc[3], cc[0] / cc[3], o); break;
    case 4: k = quarticMonic(cc[3] / cc[4], cc[2] / cc[4], cc[1] / cc[4], cc[0] / cc[4], o); break;
    default: k = companion(cc, m, o); break;
  }
  for (int i = 0; i < k; ++i) {
    if (o[i].im == 0.0) {
      if (polish) o[i].re = polishRoot(c, n, o[i].re);
    } else if (vanishesToRounding(c, n, o[i].re)) {
      o[i].im = 0.0;  // a double root that rounding split into a complex pair
    }
  }
  count += k;
  // Insertion sort by real part (at most kMaxDegree entries).
  for (int i = 1; i < count; ++i) {
    const Root key = out[i];
    int j = i - 1;
    while (j >= 0 && out[j].re > key.re) {
      out[j + 1] = out[j];
      --j;
    }
    out[j + 1] = key;
  }
  return count;
}

// Safeguarded Newton on a bracket [l, r] where p changes sign (fl, fr nonzero, opposite signs)
// and p is monotone: Newton steps that leave the bracket become bisections.
double solveBracketed(const double* c, int n, double l, double r, double fl, double fr) {
  double x = (fl * r - fr * l) / (fl - fr);  // regula falsi start
  if (!(x > l && x < r)) x = 0.5 * (l + r);
  const std::span<const double> p = view(c, n);
  for (int it = 0; it < 200; ++it) {
    const auto [f, df] = evaluateWithDerivative(p, x);
    if (f == 0.0) return x;
    if ((f < 0.0) == (fl < 0.0)) {
      l = x;
      fl = f;
    } else {
      r = x;
    }
    double xn = x - f / df;
    if (!(xn > l && xn < r)) xn = 0.5 * (l + r);
    if (std::abs(xn - x) <= 4.0 * kEps * std::max(std::abs(x), 1e-3) || r - l <= 4.0 * kEps * std::max(std::abs(l), std::abs(r)))
      return xn;
    x = xn;
  }
  return x;
}

int realRootsIn(const double* c, int n, double lo, double hi, double* out) {
  while (n > 0 && c[n] == 0.0) --n;
  if (n <= 0) return 0;
  if (n == 1) {
    const double x = -c[0] / c[1];
    if (x >= lo && x <= hi) {
      out[0] = x;
      return 1;
    }
    return 0;
  }
  if (n == 2) {
    Root q[2];
    const int k = quadratic(c[0], c[1], c[2], q);
    int count = 0;
    for (int i = 0; i < k; ++i)
      if (q[i].im == 0.0 && q[i].re >= lo && q[i].re <= hi) out[count++] = q[i].re;
    if (count == 2 && out[0] > out[1]) std::swap(out[0], out[1]);
    return count;
  }
  // Recursive isolation: the roots of p' split [lo, hi] into segments on which p is monotone,
  // so each segment holds at most one root, found where p changes sign. This needs no
  // assumption on the size of the leading coefficient: Taylor-like polynomials, whose high
  // coefficients are tiny on the interval, have far-away roots that upset closed forms.
  std::array<double, kMaxDegree> d;
  for (int i = 0; i < n; ++i) d[i] = static_cast<double>(i + 1) * c[i + 1];
  std::array<double, kMaxDegree + 1> br;
  const int nb = realRootsIn(d.data(), n - 1, lo, hi, br.data() + 1);
  br[0] = lo;
  br[nb + 1] = hi;
  const std::span<const double> p = view(c, n);
  int count = 0;
  double fl = evaluate(p, lo);
  if (fl == 0.0) out[count++] = lo;
  for (int i = 0; i <= nb; ++i) {
    const double l = br[i], r = br[i + 1];
    const double fr = evaluate(p, r);
    if (fr == 0.0) {
      if (count == 0 || out[count - 1] != r) out[count++] = r;
    } else if (fl != 0.0 && ((fl < 0.0) != (fr < 0.0))) {
      out[count++] = solveBracketed(c, n, l, r, fl, fr);
    }
    fl = fr;
  }
  return count;
}

}  // namespace detail

int effectiveDegree(std::span<const double> c) {
  int n = static_cast<int>(c.size()) - 1;
  while (n > 0) {
    double lower = 0.0;
    for (int i = 0; i < n; ++i) lower = std::max(lower, std::abs(c[i]));
    if (std::abs(c[n]) > kNegligibleLeading * lower) break;
    --n;
  }
  return std::max(n, 0);
}

int roots(std::span<const double> c, std::span<Root> out) {
  requireCoefficients(c, "poly::roots");
  const int n = static_cast<int>(c.size()) - 1;
  if (static_cast<int>(out.size()) < n)
    throw NumericError("poly::roots: output holds " + std::to_string(out.size()) + " entries, need " +
                       std::to_string(n));
  return detail::solveRoots(c.data(), n, out.data(), true);
}

int realRoots(std::span<const double> c, std::span<double> out) {
  requireCoefficients(c, "poly::realRoots");
  const int n = static_cast<int>(c.size()) - 1;
  if (static_cast<int>(out.size()) < n)
    throw NumericError("poly::realRoots: output holds " + std::to_string(out.size()) + " entries, need " +
                       std::to_string(n));
  std::array<Root, kMaxDegree> all;
  const int k = detail::solveRoots(c.data(), n, all.data(), true);
  int count = 0;
  for (int i = 0; i < k; ++i)
    if (all[i].im == 0.0) out[count++] = all[i].re;
  return count;
}

}  // namespace contacto::poly
