#pragma once
// Continuous-min formulation (paper eqs. 15 and 17): one constraint per interval,
// g_min(x) = g~(x, tau_min(x)) >= 0, tau_min the argmin of g~ over [a, b] (end points and real
// critical points). Its gradient is d g~/dx at tau_min: sum_j tau_min^j d coef_j / dx; the term
// g~'(tau_min) d tau_min/dx vanishes (interior: g~' = 0; end: tau_min fixed), eq. (17).
// g_min is only piecewise C^1: tau_min jumps when another local minimum becomes the global one.
// Hessian: at an interior tau_min, add addCriticalPointHessianTerm() to sum_j W d^2 coef_j
// (formulation.hpp); at an end point W alone is exact.
#include "contacto/constraints/formulation.hpp"

namespace contacto::constraints {

class ContinuousMin final : public IntervalFormulation {
 public:
  explicit ContinuousMin(int order = 5) : IntervalFormulation(order) {}
  ConstraintFormulation kind() const override { return ConstraintFormulation::ContinuousMin; }
  int constraintsPerInterval() const override { return 1; }

 protected:
  void computeWeights(double a, double b, std::span<const double> coef, IntervalWeights& w) const override;
};

}  // namespace contacto::constraints
