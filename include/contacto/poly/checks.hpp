#pragma once
// Boundary checks of the poly layer: coefficients finite and within kMaxDegree, intervals
// finite and non-empty. They throw contacto::NumericError naming the caller and the culprit.
#include <span>

namespace contacto::poly {

/// Throws NumericError if a coefficient is NaN/Inf ("<where>: coefficient 3 is nan"), if c is
/// empty, or if the degree exceeds kMaxDegree.
void requireCoefficients(std::span<const double> c, const char* where);

/// Throws NumericError unless a and b are finite and a < b ("<where>: empty or reversed interval
/// [a, b] = [1, 0]: expected a < b").
void requireInterval(double a, double b, const char* where);

}  // namespace contacto::poly
