#pragma once
// Polynomials as coefficient arrays in ascending powers: c[0] + c[1] t + ... + c[n] t^n.
// The Taylor expansions of the constraint layer (paper Sec. IV, g~_i around the interval middle)
// arrive in exactly this form, so no polynomial class is needed: free functions on spans.
// Everything here is allocation-free and cheap enough for IPOPT callbacks.
#include <cstddef>
#include <span>

namespace contacto::poly {

/// Largest degree supported by the allocation-free root finders (stack buffers are sized by it).
inline constexpr int kMaxDegree = 32;

/// Value and first derivative of a polynomial at one point.
struct ValueAndDerivative {
  double value;
  double derivative;
};

/// Horner evaluation of sum c[i] t^i (an empty span is the zero polynomial).
inline double evaluate(std::span<const double> c, double t) {
  double v = 0.0;
  for (std::size_t i = c.size(); i-- > 0;) v = v * t + c[i];
  return v;
}

/// Horner evaluation of the value and the derivative in one pass (the derivative recurrence
/// runs one step behind the value recurrence).
inline ValueAndDerivative evaluateWithDerivative(std::span<const double> c, double t) {
  double v = 0.0, d = 0.0;
  for (std::size_t i = c.size(); i-- > 0;) {
    d = d * t + v;
    v = v * t + c[i];
  }
  return {v, d};
}

/// Coefficients of p'(t): out[i] = (i + 1) c[i + 1]. Writes max(c.size() - 1, 0) entries and
/// returns that count; out must hold at least that many (out may alias c).
std::size_t derivative(std::span<const double> c, std::span<double> out);

/// Coefficients of q(t) = p(t + s) (Taylor shift by repeated synthetic division, O(n^2)).
/// out.size() must be >= c.size(); out may alias c.
void shift(std::span<const double> c, double s, std::span<double> out);

/// Coefficients of q(t) = p(s t): out[i] = c[i] s^i. out may alias c.
void scale(std::span<const double> c, double s, std::span<double> out);

/// Coefficients of q(u) = p(a + (b - a) u): the polynomial on [a, b] rescaled to u in [0, 1].
/// out may alias c. No interval check (b <= a is allowed here: it is a change of variable).
void rescaleToUnit(std::span<const double> c, double a, double b, std::span<double> out);

/// Coefficients of q(u) = p(m + r u) with m = (a + b)/2, r = (b - a)/2: [a, b] mapped to
/// u in [-1, 1]. Root finders work on this form so that "a coefficient is negligible" is measured
/// on the interval that matters. out may alias c.
void rescaleToSymmetric(std::span<const double> c, double a, double b, std::span<double> out);

}  // namespace contacto::poly
