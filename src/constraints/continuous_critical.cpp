#include "contacto/constraints/continuous_critical.hpp"

#include <algorithm>
#include <array>
#include <complex>

#include "contacto/poly/polynomial.hpp"
#include "contacto/poly/roots.hpp"
#include "critical_point_term.hpp"

namespace contacto::constraints {
namespace {

// One row after the two ends, in u = (tau - m) / r on [-1, 1].
struct CriticalRow {
  double u, im;
  enum Kind { RealRoot, Clamped, ComplexRealPart } kind;
};

}  // namespace

void ContinuousCritical::computeWeights(double a, double b, std::span<const double> coef, IntervalWeights& w) const {
  const int K = order();
  const int n = K + 1;
  const double mid = 0.5 * (a + b), radius = 0.5 * (b - a);
  // g~' in u (degree K - 1): the root finder works where "negligible" means "on the interval".
  std::array<double, poly::kMaxDegree> slope_in_u{};
  const std::span<double> d(slope_in_u.data(), static_cast<std::size_t>(K));
  poly::derivative(coef, d);
  poly::rescaleToSymmetric(d, a, b, d);
  std::array<poly::Root, poly::kMaxDegree> roots{};
  std::array<CriticalRow, poly::kMaxDegree> rows{};
  const int wanted = K - 1;
  int count = 0;
  const int found = poly::roots(d, std::span<poly::Root>(roots.data(), roots.size()));
  for (int i = 0; i < found && count < wanted; ++i) {
    const poly::Root& z = roots[static_cast<std::size_t>(i)];
    const bool complex = z.im != 0.0;
    for (int copy = 0; copy < (complex ? 2 : 1) && count < wanted; ++copy)
      rows[static_cast<std::size_t>(count++)] = {z.re, z.im, complex ? CriticalRow::ComplexRealPart : CriticalRow::RealRoot};
  }
  while (count < wanted) rows[static_cast<std::size_t>(count++)] = {1.0, 0.0, CriticalRow::Clamped};  // degree drop
  for (int i = 0; i < count; ++i) {
    CriticalRow& row = rows[static_cast<std::size_t>(i)];
    if (row.u <= -1.0 || row.u >= 1.0) row = {std::clamp(row.u, -1.0, 1.0), 0.0, CriticalRow::Clamped};
  }
  std::sort(rows.begin(), rows.begin() + count, [](const CriticalRow& x, const CriticalRow& y) { return x.u < y.u; });

  for (int r = 0; r < n; ++r) {
    double tau = r == 0 ? a : b;
    CriticalRow::Kind kind = CriticalRow::Clamped;
    double im = 0.0;
    if (r >= 2) {
      const CriticalRow& row = rows[static_cast<std::size_t>(r - 2)];
      tau = mid + radius * row.u;
      kind = row.kind;
      im = radius * row.im;
    }
    w.points[r] = tau;
    double power = 1.0;
    for (int j = 0; j < n; ++j) {
      w.value(r, j) = w.gradient(r, j) = power;
      power *= tau;
    }
    if (kind == CriticalRow::ComplexRealPart) {
      // tau = Re z moves with x while g~'(tau) != 0 (file comment): gradient weight
      // tau^j - g~'(tau) Re(j z^(j-1) / g~''(z)).
      const std::complex<double> z(tau, im);
      std::complex<double> curvature(0.0), z_power(1.0);
      for (int j = 2; j < n; ++j) {
        curvature += static_cast<double>(j * (j - 1)) * coef[static_cast<std::size_t>(j)] * z_power;
        z_power *= z;
      }
      double slope = 0.0, tau_power = 1.0;
      for (int j = 1; j < n; ++j) {
        slope += j * coef[static_cast<std::size_t>(j)] * tau_power;
        tau_power *= tau;
      }
      if (std::abs(curvature) > 0.0) {
        z_power = 1.0;  // z^(j-1)
        for (int j = 1; j < n; ++j) {
          w.gradient(r, j) -= slope * std::real(static_cast<double>(j) * z_power / curvature);
          z_power *= z;
        }
      }
    }
    // Interior real critical points move with x: the Hessian term of formulation.hpp.
    detail::setCriticalPointTerm(a, b, coef, kind == CriticalRow::RealRoot ? tau : a, r, w);
  }
}

}  // namespace contacto::constraints
