#pragma once
// Sampled formulation (the approach of refs. [3] and [8]): g~(tau_i) >= 0 at S fixed points
// tau_i = a + s_i (b - a) of each interval. Exact at the samples, blind in between.
#include <vector>

#include "contacto/constraints/formulation.hpp"

namespace contacto::constraints {

class Sampled final : public IntervalFormulation {
 public:
  /// S uniform fractions including both ends (S = 1: the middle). Throws InputError if S < 1.
  Sampled(int order, int samples);
  /// Given fractions s_i in [0, 1] of the interval. Throws InputError if empty or outside [0, 1].
  Sampled(int order, std::vector<double> fractions);
  ConstraintFormulation kind() const override { return ConstraintFormulation::Sampled; }
  int constraintsPerInterval() const override { return static_cast<int>(fractions_.size()); }
  const std::vector<double>& fractions() const { return fractions_; }

 protected:
  void computeWeights(double a, double b, std::span<const double> coef, IntervalWeights& w) const override;

 private:
  std::vector<double> fractions_;
};

}  // namespace contacto::constraints
