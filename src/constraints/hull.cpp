#include "contacto/constraints/hull.hpp"

#include "contacto/poly/bernstein.hpp"

namespace contacto::constraints {

void Hull::computeWeights(double a, double b, std::span<const double>, IntervalWeights& w) const {
  if (reuseCachedWeights(a, b, w)) return;  // the weights depend on [a, b] only
  poly::powerToBernsteinMatrix(order(), a, b, w.value);           // beta = M coef
  w.gradient = w.value;
}

}  // namespace contacto::constraints
