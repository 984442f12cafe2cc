#pragma once
// Continuous-critical formulation (the paper's backup, end of Sec. IV): g~ >= 0 at both ends and
// at every critical point of g~ in [a, b] (all minimizers and maximizers, and the real parts of
// complex roots of g~').
//
// Fixed count: g~' has degree K - 1, so at most K - 1 critical points (a complex pair gives one
// real part): K + 1 slots. Slot 0 = a, slot 1 = b, then the critical points in [a, b] in
// ascending order, then the unused slots repeat the minimum (the lowest of the end and real
// critical slots, i.e. continuous-min's constraint). A duplicated constraint has the same value
// and gradient as its original, so it adds nothing to the feasible set; when it is active the
// active gradients are linearly dependent (LICQ fails for that interval) while MFCQ still holds,
// so multipliers stay bounded and IPOPT (whose KKT factorization handles the rank loss by its
// inertia correction) is not disturbed in practice. A slot changes meaning when a critical point
// enters or leaves the interval: the slot's value jumps to a value >= the minimum.
//
// Gradients: real critical points and ends as in eq. (17). A real part tau = Re z of a complex
// root z of g~' moves with x and g~'(tau) != 0: by implicit differentiation
// dz/dcoef_j = -j z^(j-1) / g~''(z), so the gradient weight is
// tau^j - g~'(tau) Re(j z^(j-1) / g~''(z)) (the value weight stays tau^j).
// Hessian: real critical slots carry IntervalWeights::slope / ::curvature for
// addCriticalPointHessianTerm(); complex real-part slots do not (W alone approximates them).
#include "contacto/constraints/formulation.hpp"

namespace contacto::constraints {

class ContinuousCritical final : public IntervalFormulation {
 public:
  explicit ContinuousCritical(int order = 5) : IntervalFormulation(order) {}
  FormulationKind kind() const override { return FormulationKind::ContinuousCritical; }
  int constraintsPerInterval() const override { return order() + 1; }

 protected:
  void computeWeights(double a, double b, std::span<const double> coef, IntervalWeights& w) const override;
};

}  // namespace contacto::constraints
