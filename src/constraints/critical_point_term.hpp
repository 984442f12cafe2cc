#pragma once
// Internal: fills IntervalWeights::slope / ::curvature for one constraint (formulation.hpp,
// Hessian caveat). Shared by continuous-min and continuous-critical.
#include <algorithm>
#include <cmath>
#include <span>

#include "contacto/constraints/formulation.hpp"

namespace contacto::constraints::detail {

/// Row r of w.slope = j tau^(j-1) and w.curvature[r] = g~''(tau) if tau is strictly inside (a, b)
/// (an interior critical point) and g~'' is not degenerate (kDegenerateCurvature); zeros
/// otherwise (end points: tau does not move with x).
inline void setCriticalPointTerm(double a, double b, std::span<const double> coef, double tau, int r,
                                 IntervalWeights& w) {
  const int K = static_cast<int>(coef.size()) - 1;
  auto clear = [&] {
    for (int j = 0; j <= K; ++j) w.slope(r, j) = 0.0;
    w.curvature[r] = 0.0;
  };
  if (!(tau > a && tau < b)) return clear();
  double curvature = 0.0;  // g~''(tau) by Horner
  for (int j = K; j >= 2; --j) curvature = curvature * tau + static_cast<double>(j * (j - 1)) * coef[j];
  double size = 0.0, power = 1.0;  // sum_j j (j - 1) |coef_j| h^(j-2)
  const double h = std::max(std::abs(a), std::abs(b));
  for (int j = 2; j <= K; ++j) {
    size += static_cast<double>(j * (j - 1)) * std::abs(coef[j]) * power;
    power *= h;
  }
  if (!(std::abs(curvature) > kDegenerateCurvature * size)) return clear();
  w.slope(r, 0) = 0.0;
  power = 1.0;  // tau^(j-1)
  for (int j = 1; j <= K; ++j) {
    w.slope(r, j) = j * power;
    power *= tau;
  }
  w.curvature[r] = curvature;
}

}  // namespace contacto::constraints::detail
