#pragma once
/// \file
/// The constraint formulation of one interval [-h, h] (paper Sec. IV), as the force problem uses
/// it: a thin adapter over the constraints layer (contacto::constraints::IntervalFormulation).
/// Every constraint row is a linear combination  sum_m W_m g_m  of the Taylor coefficients g_m
/// of g~ (value weights W), its Jacobian  sum_m G_m dg_m/dx  (gradient weights G, = W except for
/// the critical variant's real parts of complex roots), and, added here, a flag telling which
/// rows sit at an interior critical point tau(x) of g~ (they move with x: their exact Hessian has
/// the envelope term -a a^T / g~''(tau), a = d g~'(tau)/dx, see docs/forces.md).
///   continuous-min:      one row, tau* = argmin of g~ on the interval (eqs. 15, 17)
///   continuous-critical: K + 1 rows: both ends, then clamp(Re z) for EVERY root z of g~' (K - 1
///                        values, complex pairs twice), sorted: continuous in x, unlike slots
///                        that change meaning when a critical point enters or leaves (this
///                        variant is implemented here, not by the constraints layer)
///   sampled:             S rows at uniform points including both ends (S = 1: the middle)
///   hull:                K + 1 rows: the Bernstein coefficients of g~ on the interval (ref. [2])
#include <memory>
#include <vector>

#include "contacto/constraints/formulation.hpp"
#include "contacto/forces/force_settings.hpp"

namespace contacto {

/// The constraints layer's kind for a formulation.
constraints::FormulationKind formulationKind(ConstraintFormulation formulation);

/// Weights of one formulation on one interval [-h, h].
class RowWeights {
 public:
  /// Continuous-min, order 1 on [-1, 1] (placeholder until assigned).
  RowWeights() : RowWeights(ConstraintFormulation::ContinuousMin, 1, 1.0, 1) {}
  /// InputError for K < 1, h <= 0 or samples < 1 (Sampled).
  RowWeights(ConstraintFormulation formulation, int order, double h, int samples);
  /// Rows at the given fixed points tau in [-h, h] (the exchange strategy's rows: smooth in x).
  /// InputError for no point, or a point outside [-h, h].
  static RowWeights atPoints(int order, double h, const std::vector<double>& taus);

  int order() const { return order_; }
  double halfWidth() const { return h_; }
  /// Rows per constraint function on this interval (fixed).
  int rows() const { return rows_; }
  /// True when the weights depend on the coefficients (continuous-min / -critical).
  bool adaptive() const { return adaptive_; }

  /// For coefficients c[0..K]: value weights w and gradient weights gw (row-major rows() x (K+1)),
  /// the tau of each row (NaN for interior hull rows) and, if given, the stationary flags.
  /// No allocation.
  void compute(const double* c, double* w, double* gw, double* tau, unsigned char* stationary = nullptr) const;

 private:
  std::shared_ptr<const constraints::IntervalFormulation> formulation_;
  int order_ = 1;
  double h_ = 1.0;
  int rows_ = 1;
  bool adaptive_ = true;
  bool critical_ = false;
  std::vector<double> fixedPoints_;  // atPoints(): the rows' tau
  void criticalSlots(const double* c, double* w, double* gw, double* tau, unsigned char* stationary) const;
  mutable constraints::IntervalWeights weights_;
  mutable std::vector<double> values_;
};

}  // namespace contacto
