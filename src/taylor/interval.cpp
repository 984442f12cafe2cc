// Rigorous sin / cos on intervals (interval.hpp).
//
// A point x: k = nearest integer to x / (pi/2), r = x - k pi/2 evaluated in interval arithmetic
// with pi/2 = kPio2Hi + kPio2Lo (kPio2Hi the double nearest pi/2, kPio2Lo an enclosure of the
// rest), so |r| <= pi/4 + tiny; then sin r and cos r from their Taylor polynomials of degree 23
// and 22 in interval arithmetic (coefficients 1/n! enclosed by interval division) plus the
// Lagrange remainder |r|^24 / 24! (every derivative of sin and cos is bounded by 1), and the
// quadrant from k mod 4. An interval [a, b]: the hull of the end values plus +-1 wherever a
// maximum or minimum may lie inside (decided on enclosures of the critical points, so an
// uncertain case includes the extremum: a superset, never a miss).
#include "contacto/taylor/interval.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace contacto {

namespace {

constexpr double kPio2Hi = 1.5707963267948966;  // double nearest pi/2 (= M_PI_2), below pi/2
// pi/2 - kPio2Hi = 6.123233995736766e-17 (= cos(M_PI_2)); a wider enclosure than needed.
const Interval kPio2Lo{6.1232339957367e-17, 6.1232339957368e-17};

constexpr int kTerms = 24;  // Taylor polynomials up to degree 23; remainder from degree 24

struct InverseFactorials {
  std::array<Interval, kTerms + 1> v;
  InverseFactorials() {
    v[0] = Interval(1.0);
    for (int n = 1; n <= kTerms; ++n) v[static_cast<std::size_t>(n)] = v[static_cast<std::size_t>(n - 1)] / static_cast<double>(n);
  }
};

const InverseFactorials& inverseFactorials() {
  static const InverseFactorials table;
  return table;
}

Interval pio2() { return Interval(kPio2Hi) + kPio2Lo; }

/// sin and cos of r, |r| <= 0.8 (an interval).
void sinCosReduced(const Interval& r, Interval& s, Interval& c) {
  const auto& f = inverseFactorials().v;
  const Interval r2 = square(r);
  // sin r = r sum_{n=0..11} (-1)^n r^(2n) / (2n+1)!,  cos r = sum_{n=0..11} (-1)^n r^(2n) / (2n)!
  Interval ps = f[23] * -1.0, pc = f[22] * -1.0;  // n = 11: (-1)^11
  for (int n = 10; n >= 0; --n) {
    const double sign = (n % 2 == 0) ? 1.0 : -1.0;
    ps = ps * r2 + f[static_cast<std::size_t>(2 * n + 1)] * sign;
    pc = pc * r2 + f[static_cast<std::size_t>(2 * n)] * sign;
  }
  ps = ps * r;
  // Remainder of both: |R| <= |r|^24 / 24!.
  const double m = r.mag();
  double m24 = 1.0;
  for (int i = 0; i < kTerms; ++i) m24 = rounding::up(m24 * m);
  const double e = rounding::up(m24 * f[kTerms].upper());
  const Interval rem(-e, e);
  s = intersect(ps + rem, Interval(-1.0, 1.0));
  c = intersect(pc + rem, Interval(-1.0, 1.0));
}

/// sin and cos of a double.
void sinCosPoint(double x, Interval& s, Interval& c) {
  if (!std::isfinite(x) || std::fabs(x) > 1e9) {
    s = c = std::isnan(x) ? Interval::invalid() : Interval(-1.0, 1.0);
    return;
  }
  const double k = std::nearbyint(x / kPio2Hi);
  const Interval r = (Interval(x) - Interval(k) * kPio2Hi) - kPio2Lo * k;
  Interval sr, cr;
  sinCosReduced(r, sr, cr);
  const auto quadrant = static_cast<int>(((static_cast<std::int64_t>(k) % 4) + 4) % 4);
  switch (quadrant) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

/// Whether [a, b] may contain offset + 2 pi n for some integer n (width of [a, b] < 2 pi).
bool mayContain(double a, double b, const Interval& offset) {
  const Interval two_pi = pio2() * 4.0;
  const double n0 = std::floor((a - offset.upper()) / two_pi.lower());
  for (double n = n0 - 1.0; n <= n0 + 2.0; n += 1.0) {
    const Interval point = offset + two_pi * n;
    if (point.upper() >= a && point.lower() <= b) return true;
  }
  return false;
}

}  // namespace

Interval piInterval() { return pio2() * 2.0; }

void scalarSinCos(const Interval& x, Interval& s, Interval& c) {
  if (!x.isValid()) {
    s = c = Interval::invalid();
    return;
  }
  if (x.isPoint()) {
    sinCosPoint(x.lower(), s, c);
    return;
  }
  const double a = x.lower(), b = x.upper();
  if (!std::isfinite(a) || !std::isfinite(b) || b - a > 6.0 || std::fabs(a) > 1e9 || std::fabs(b) > 1e9) {
    s = c = Interval(-1.0, 1.0);
    return;
  }
  Interval sa, ca, sb, cb;
  sinCosPoint(a, sa, ca);
  sinCosPoint(b, sb, cb);
  s = hull(sa, sb);
  c = hull(ca, cb);
  const Interval half_pi = pio2(), pi = half_pi * 2.0;
  // sin: maxima at pi/2 + 2 pi n, minima at -pi/2 + 2 pi n; cos: maxima at 2 pi n, minima at pi + 2 pi n.
  if (mayContain(a, b, half_pi)) s = Interval(s.lower(), 1.0);
  if (mayContain(a, b, -half_pi)) s = Interval(-1.0, s.upper());
  if (mayContain(a, b, Interval(0.0))) c = Interval(c.lower(), 1.0);
  if (mayContain(a, b, pi)) c = Interval(-1.0, c.upper());
}

Interval sin(const Interval& x) {
  Interval s, c;
  scalarSinCos(x, s, c);
  return s;
}

Interval cos(const Interval& x) {
  Interval s, c;
  scalarSinCos(x, s, c);
  return c;
}

}  // namespace contacto
