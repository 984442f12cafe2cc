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

// Unchecked: candidate points of p' (degree n of p >= 2) in [a, b], ascending.
int candidates(const double* c, int n, double a, double b, double* out, bool complexParts) {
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
  // end is not lost to rounding of the change of variable).
  std::array<Root, kMaxDegree> rs;
  std::array<double, kMaxDegree> real;
  const double wide = 1.0 + 1e-12;
  int k = detail::realRootsIn(du.data(), nd, -wide, wide, real.data());
  for (int i = 0; i < k; ++i) rs[i] = {real[i], 0.0};
  if (complexParts) {
    // Real parts of complex pairs from the closed forms (companion matrix above degree 4).
    std::array<Root, kMaxDegree> all;
    const int na = detail::solveRoots(du.data(), nd, all.data(), false);
    for (int i = 0; i < na; ++i)
      if (all[i].im != 0.0) rs[k++] = all[i];
  }
  int count = 0;
  for (int i = 0; i < k; ++i) {
    if (rs[i].im != 0.0 && !complexParts) continue;
    const double u = rs[i].re;
    if (!(u >= -1.0 - 1e-9 && u <= 1.0 + 1e-9)) continue;
    double t = mid + rad * u;
    if (rs[i].im == 0.0) t = detail::polishRoot(d.data(), nd, t);  // Newton on the original p'
    if (t < a || t > b) {
      if (t < a - 1e-9 * (b - a) || t > b + 1e-9 * (b - a)) continue;
      t = std::clamp(t, a, b);
    }
    out[count++] = t;
  }
  std::sort(out, out + count);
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
  std::array<double, kMaxDegree> pts;
  const int k = candidates(c.data(), n, a, b, pts.data(), which == CriticalSet::RealAndComplexParts);
  std::copy(pts.begin(), pts.begin() + k, out.begin());
  return k;
}

IntervalMinimum intervalMinimum(std::span<const double> c, double a, double b) {
  requireCoefficients(c, "poly::intervalMinimum");
  requireInterval(a, b, "poly::intervalMinimum");
  const int n = static_cast<int>(c.size()) - 1;
  IntervalMinimum best{evaluate(c, a), a};
  const double vb = evaluate(c, b);
  if (vb < best.value) best = {vb, b};
  std::array<double, kMaxDegree> pts;
  const int k = candidates(c.data(), n, a, b, pts.data(), false);
  for (int i = 0; i < k; ++i) {
    const double v = evaluate(c, pts[i]);
    if (v < best.value) best = {v, pts[i]};
  }
  return best;
}

}  // namespace contacto::poly
