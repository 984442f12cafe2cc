#include "contacto/poly/interval_minimum.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "contacto/core/error.hpp"

#include "contacto/poly/checks.hpp"
#include "contacto/poly/polynomial.hpp"
#include "contacto/poly/roots.hpp"

namespace contacto::poly {
namespace {

// Unchecked: stationary candidates of p (degree n >= 2) in [a, b] as roots of p' in t: real ones
// (im == 0) and, if complexParts, complex pairs whose real part lies in [a, b] (im scaled to t).
// At most n - 1 entries (real ones first if the two root finders disagree), sorted by re.
int candidates(const double* c, int n, double a, double b, Root* out, bool complexParts) {
  if (n < 2) return 0;
  std::array<double, kMaxDegree> d, du;
  const int nd = n - 1;  // degree of p'
  for (int i = 0; i <= nd; ++i) d[i] = static_cast<double>(i + 1) * c[i + 1];
  // p'(m + r u) on u in [-1, 1]: the negligible-leading rule then compares terms on the interval.
  const double mid = 0.5 * (a + b), rad = 0.5 * (b - a);
  const std::span<const double> dspan(d.data(), nd + 1);
  const std::span<double> duspan(du.data(), nd + 1);
  if (mid != 0.0) {
    shift(dspan, mid, duspan);
    scale(duspan, rad, duspan);
  } else {
    scale(dspan, rad, duspan);
  }
  // Real critical points by robust isolation on [-1, 1] (slightly widened so that a root on an
  // end is not lost to rounding of the change of variable), then Newton on the original p'.
  std::array<double, kMaxDegree> real;
  const double wide = 1.0 + 1e-12;
  const int k = detail::realRootsIn(du.data(), nd, -wide, wide, real.data());
  int count = 0;
  for (int i = 0; i < k; ++i) {
    double t = detail::polishRoot(d.data(), nd, mid + rad * real[i]);
    if (t < a || t > b) {
      if (t < a - 1e-9 * (b - a) || t > b + 1e-9 * (b - a)) continue;
      t = std::clamp(t, a, b);
    }
    out[count++] = {t, 0.0};
  }
  if (complexParts) {
    // Real parts of complex pairs from the closed forms (companion matrix above degree 4).
    std::array<Root, kMaxDegree> all;
    const int na = detail::solveRoots(du.data(), nd, all.data(), false);
    for (int i = 0; i < na && count < nd; ++i) {
      if (all[i].im == 0.0 || !(all[i].re >= -1.0 && all[i].re <= 1.0)) continue;
      out[count++] = {mid + rad * all[i].re, rad * all[i].im};
    }
  }
  std::sort(out, out + count, [](const Root& x, const Root& y) { return x.re < y.re; });
  return count;
}

}  // namespace

int criticalPoints(std::span<const double> c, double a, double b, std::span<double> out, CriticalSet which) {
  requireCoefficients(c, "poly::criticalPoints");
  requireInterval(a, b, "poly::criticalPoints");
  const int n = static_cast<int>(c.size()) - 1;
  const std::size_t need = n >= 2 ? static_cast<std::size_t>(n - 1) : 0;
  if (out.size() < need)
    throw NumericError("poly::criticalPoints: output holds " + std::to_string(out.size()) + " entries, need " +
                       std::to_string(need));
  std::array<Root, kMaxDegree> pts;
  const int k = candidates(c.data(), n, a, b, pts.data(), which == CriticalSet::RealAndComplexParts);
  for (int i = 0; i < k; ++i) out[i] = pts[i].re;
  return k;
}

int criticalRoots(std::span<const double> c, double a, double b, std::span<Root> out, CriticalSet which) {
  requireCoefficients(c, "poly::criticalRoots");
  requireInterval(a, b, "poly::criticalRoots");
  const int n = static_cast<int>(c.size()) - 1;
  const std::size_t need = n >= 2 ? static_cast<std::size_t>(n - 1) : 0;
  if (out.size() < need)
    throw NumericError("poly::criticalRoots: output holds " + std::to_string(out.size()) + " entries, need " +
                       std::to_string(need));
  return candidates(c.data(), n, a, b, out.data(), which == CriticalSet::RealAndComplexParts);
}

IntervalMinimum intervalMinimum(std::span<const double> c, double a, double b) {
  requireCoefficients(c, "poly::intervalMinimum");
  requireInterval(a, b, "poly::intervalMinimum");
  const int n = static_cast<int>(c.size()) - 1;
  IntervalMinimum best{evaluate(c, a), a};
  const double vb = evaluate(c, b);
  if (vb < best.value) best = {vb, b};
  std::array<Root, kMaxDegree> pts;
  const int k = candidates(c.data(), n, a, b, pts.data(), false);
  for (int i = 0; i < k; ++i) {
    const double v = evaluate(c, pts[i].re);
    if (v < best.value) best = {v, pts[i].re};
  }
  return best;
}

}  // namespace contacto::poly
