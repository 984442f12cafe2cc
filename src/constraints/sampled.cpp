#include "contacto/constraints/sampled.hpp"

#include <string>

#include "contacto/core/error.hpp"

namespace contacto::constraints {
namespace {
std::vector<double> uniformFractions(int samples) {
  if (samples < 1)
    throw InputError("sampled formulation: samples per interval S = " + std::to_string(samples) + " (expected >= 1)");
  if (samples == 1) return {0.5};
  std::vector<double> s(samples);
  for (int i = 0; i < samples; ++i) s[i] = static_cast<double>(i) / (samples - 1);
  return s;
}
}  // namespace

Sampled::Sampled(int order, int samples) : Sampled(order, uniformFractions(samples)) {}

Sampled::Sampled(int order, std::vector<double> fractions) : IntervalFormulation(order), fractions_(std::move(fractions)) {
  if (fractions_.empty()) throw InputError("sampled formulation: no sample fractions (expected at least one)");
  for (std::size_t i = 0; i < fractions_.size(); ++i)
    if (!(fractions_[i] >= 0.0 && fractions_[i] <= 1.0))
      throw InputError("sampled formulation: sample fraction " + std::to_string(i) + " = " +
                       std::to_string(fractions_[i]) + " (expected in [0, 1])");
}

void Sampled::computeWeights(double a, double b, std::span<const double>, IntervalWeights& w) const {
  if (reuseCachedWeights(a, b, w)) return;  // the weights depend on [a, b] only
  for (int r = 0; r < constraintsPerInterval(); ++r) {
    const double tau = a + fractions_[r] * (b - a);
    w.points[r] = tau;
    double power = 1.0;
    for (int j = 0; j <= order(); ++j) {
      w.value(r, j) = power;
      power *= tau;
    }
  }
  w.gradient = w.value;
}

}  // namespace contacto::constraints
