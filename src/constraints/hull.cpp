#include "contacto/constraints/hull.hpp"

#include "contacto/poly/bernstein.hpp"

namespace contacto::constraints {

void Hull::computeWeights(double a, double b, std::span<const double>, IntervalWeights& w) const {
  if (w.cacheValid && w.cacheOwner == this && w.cachedA == a && w.cachedB == b) return;  // weights depend on [a, b] only
  poly::powerToBernsteinMatrix(order(), a, b, w.value);           // beta = M coef
  w.gradient = w.value;
  w.cachedA = a;
  w.cachedB = b;
  w.cacheValid = true;
  w.cacheOwner = this;
}

}  // namespace contacto::constraints
