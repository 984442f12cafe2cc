#pragma once
// Hull formulation (ref. [2], Lengagne et al.): every Bernstein coefficient of g~ on [a, b] is
// >= 0 (K + 1 constraints). A polynomial lies in the convex hull of its Bernstein coefficients, so
// this is sufficient but conservative: min_k beta_k <= min g~. The map coef -> beta is linear
// (poly::powerToBernsteinMatrix), so the weights are its rows and the Jacobian rows follow.
#include "contacto/constraints/formulation.hpp"

namespace contacto::constraints {

class Hull final : public IntervalFormulation {
 public:
  explicit Hull(int order = 5) : IntervalFormulation(order) {}
  ConstraintFormulation kind() const override { return ConstraintFormulation::Hull; }
  int constraintsPerInterval() const override { return order() + 1; }

 protected:
  void computeWeights(double a, double b, std::span<const double> coef, IntervalWeights& w) const override;
};

}  // namespace contacto::constraints
