#include "contacto/constraints/continuous_min.hpp"

#include "contacto/poly/interval_minimum.hpp"
#include "critical_point_term.hpp"

namespace contacto::constraints {

void ContinuousMin::computeWeights(double a, double b, std::span<const double> coef, IntervalWeights& w) const {
  const poly::IntervalMinimum m = poly::intervalMinimum(coef, a, b);  // eq. (15)
  w.points[0] = m.argmin;
  double power = 1.0;
  for (int j = 0; j <= order(); ++j) {
    w.value(0, j) = power;
    w.gradient(0, j) = power;  // eq. (17): the d tau_min / dx term vanishes
    power *= m.argmin;
  }
  // Hessian term of an interior minimizer (formulation.hpp): g~'(tau_min) = 0 there.
  detail::setCriticalPointTerm(a, b, coef, m.argmin, 0, w);
}

}  // namespace contacto::constraints
