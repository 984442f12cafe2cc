#include "contacto/constraints/continuous_critical.hpp"

#include <array>
#include <complex>

#include "contacto/poly/interval_minimum.hpp"
#include "contacto/poly/polynomial.hpp"
#include "critical_point_term.hpp"

namespace contacto::constraints {
namespace {

using Complex = std::complex<double>;

// g~'(z) and g~''(z) at complex z, from the coefficients of g~.
void derivativesAt(std::span<const double> c, Complex z, Complex& d1, Complex& d2) {
  d1 = 0.0;
  d2 = 0.0;
  for (std::size_t j = c.size(); j-- > 2;) {
    d2 = d2 * z + static_cast<double>(j * (j - 1)) * c[j];
  }
  for (std::size_t j = c.size(); j-- > 1;) d1 = d1 * z + static_cast<double>(j) * c[j];
}

}  // namespace

void ContinuousCritical::computeWeights(double a, double b, std::span<const double> coef, IntervalWeights& w) const {
  const int K = order();
  std::array<poly::Root, poly::kMaxDegree> roots;
  const int k = poly::criticalRoots(coef, a, b, roots, poly::CriticalSet::RealAndComplexParts);
  // Ends and complex real parts get no critical-point Hessian term (tau = a is outside (a, b));
  // real critical slots get theirs after setPoint.
  auto setPoint = [&](int slot, double tau) {
    detail::setCriticalPointTerm(a, b, coef, a, slot, w);
    w.points[slot] = tau;
    double power = 1.0;
    for (int j = 0; j <= K; ++j) {
      w.value(slot, j) = power;
      w.gradient(slot, j) = power;
      power *= tau;
    }
  };
  setPoint(0, a);
  setPoint(1, b);
  int best = poly::evaluate(coef, b) < poly::evaluate(coef, a) ? 1 : 0;
  double bestValue = poly::evaluate(coef, best == 0 ? a : b);
  int slot = 2;
  for (int i = 0; i < k; ++i, ++slot) {
    if (roots[i].im == 0.0) {
      setPoint(slot, roots[i].re);  // interior critical point: eq. (17) applies
      detail::setCriticalPointTerm(a, b, coef, roots[i].re, slot, w);
      const double v = poly::evaluate(coef, roots[i].re);
      if (v < bestValue) {
        bestValue = v;
        best = slot;
      }
      continue;
    }
    // Complex root z of g~': polish by complex Newton, then the moving real part's gradient.
    Complex z(roots[i].re, roots[i].im), d1, d2;
    for (int it = 0; it < 3; ++it) {
      derivativesAt(coef, z, d1, d2);
      if (d2 == 0.0) break;
      const Complex zn = z - d1 / d2;
      if (!(zn.real() >= a && zn.real() <= b) || zn.imag() == 0.0) break;
      z = zn;
    }
    derivativesAt(coef, z, d1, d2);
    const double tau = z.real();
    setPoint(slot, tau);
    if (std::abs(d2) > 0.0) {
      const double slope = poly::evaluateWithDerivative(coef, tau).derivative;
      Complex zpow = 1.0;  // z^(j-1)
      for (int j = 1; j <= K; ++j) {
        w.gradient(slot, j) -= slope * (static_cast<double>(j) * zpow / d2).real();
        zpow *= z;
      }
    }
  }
  for (; slot <= K; ++slot) {  // unused slots: duplicates of the minimum
    w.points[slot] = w.points[best];
    w.value.row(slot) = w.value.row(best);
    w.gradient.row(slot) = w.gradient.row(best);
    w.slope.row(slot) = w.slope.row(best);
    w.curvature[slot] = w.curvature[best];
  }
}

}  // namespace contacto::constraints
