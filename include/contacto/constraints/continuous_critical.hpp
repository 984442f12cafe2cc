#pragma once
// Continuous-critical formulation (the paper's backup, end of Sec. IV): g~ >= 0 at both ends and
// at every critical point of g~ in [a, b].
//
// K + 1 rows, each continuous in x: row 0 = a, row 1 = b, then clamp(Re z) to [a, b] for EVERY
// root z of g~' (K - 1 of them, a complex pair counted twice, a root lost to a degree drop counted
// at b), sorted. Roots move continuously with the coefficients, and so do clamping and sorting,
// so no row changes meaning (or jumps in value) when a critical point enters or leaves the
// interval: filling unused rows with another point instead (e.g. the minimum) made IPOPT stall
// (1700+ iterations on an inactive force problem, docs/forces.md).
//
// Gradients: real critical points and ends as in eq. (17). A real part tau = Re z of a complex
// root z of g~' moves with x and g~'(tau) != 0: by implicit differentiation of g~'(z) = 0,
// dz/dcoef_j = -j z^(j-1) / g~''(z), so the gradient weight is
// tau^j - g~'(tau) Re(j z^(j-1) / g~''(z)) (the value weight stays tau^j).
// Hessian: real interior critical rows carry IntervalWeights::slope / ::curvature for
// addCriticalPointHessianTerm(); complex real-part rows do not (W alone approximates them).
#include "contacto/constraints/formulation.hpp"

namespace contacto::constraints {

class ContinuousCritical final : public IntervalFormulation {
 public:
  explicit ContinuousCritical(int order = 5) : IntervalFormulation(order) {}
  ConstraintFormulation kind() const override { return ConstraintFormulation::ContinuousCritical; }
  int constraintsPerInterval() const override { return order() + 1; }

 protected:
  void computeWeights(double a, double b, std::span<const double> coef, IntervalWeights& w) const override;
};

}  // namespace contacto::constraints
