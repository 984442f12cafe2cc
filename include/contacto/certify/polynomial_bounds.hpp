#pragma once
// Rigorous bounds of an interval polynomial over an interval of tau (the last step of a Taylor
// model, docs/certificate.md): P(tau) = sum_j C_j tau^j with interval coefficients C_j. For every
// choice of real coefficients c_j in C_j and every tau in [tau_lo, tau_hi],
//     lower <= sum_j c_j tau^j <= upper.
// This is what a Taylor model with a Lagrange remainder needs: g(t_mid + tau) = p_K(tau) +
// c_{K+1}(tau) tau^(K+1) with c_{K+1}(tau) in C_{K+1} (the enclosure of g^(K+1)/(K+1)! over the
// interval), so g(t_mid + tau) is the value at tau of one of the polynomials of the box.
//
// Method: Bernstein enclosure (the polynomial on [a, b] lies between the min and max of its
// Bernstein coefficients), computed in interval arithmetic from the power form re-expanded on
// each sub-interval, with best-first subdivision of the sub-interval holding the lowest bound
// until the bound is within the tolerance of an attained value (the upper end of P's
// enclosure at a sub-interval end), or the node budget is spent. The result is rigorous
// whatever the tolerance: the tolerance only decides how much work goes into tightness.
#include <span>

#include "contacto/taylor/interval.hpp"

namespace contacto::certify {

struct PolynomialBoundSettings {
  double relative_tolerance = 1e-3;  ///< stop when lower >= estimate - max(abs, rel |estimate|)
  double absolute_tolerance = 1e-9;
  int max_nodes = 48;                ///< sub-intervals examined at most
};

struct PolynomialBounds {
  double lower = 0.0;     ///< rigorous lower bound over the interval and the coefficient box
  double upper = 0.0;     ///< rigorous upper bound
  double estimate = 0.0;  ///< an attained upper estimate of the minimum (>= the true minimum of the worst polynomial)
  double argmin = 0.0;    ///< tau where `estimate` was found
  int nodes = 0;          ///< sub-intervals examined
  bool finite = false;    ///< false if some coefficient is not finite (then lower = -inf, upper = +inf)
};

/// Bounds of sum_j C_j tau^j over [tau_lo, tau_hi] (tau_lo <= tau_hi, degree <= 15).
PolynomialBounds polynomialBounds(std::span<const Interval> coefficients, double tau_lo, double tau_hi,
                                  const PolynomialBoundSettings& settings = {});

}  // namespace contacto::certify
