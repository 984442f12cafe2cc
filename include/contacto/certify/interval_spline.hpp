#pragma once
// Rigorous Taylor coefficients of a B-spline at an interval of expansion points: enclosures of
// S^(j)(t) / j! for every t in [t.lo, t.hi] (a point interval for the polynomial part of a
// Taylor model, the interval hull for its remainder): at a point by de Boor's algorithm on the
// derivative control points run in interval arithmetic, over an interval by the centred form
// (the point coefficients at its middle, re-expanded by Horner over the offset). The spline's knots and control points (doubles)
// are the exact data; nothing is rounded unaccounted for.
#include <vector>

#include <Eigen/Core>

#include "contacto/spline/bspline.hpp"
#include "contacto/taylor/interval.hpp"

namespace contacto::certify {

/// Workspace + evaluation for one spline.
class IntervalSplineExpansion {
 public:
  explicit IntervalSplineExpansion(const BSpline& spline);

  /// coefficients(d, j) encloses S_d^(j)(t) / j! for all t in `t` (which must lie in `span`'s
  /// closed knot interval: the span's polynomial piece is used), j = 0..max_order (zero beyond
  /// the degree). coefficients is resized to dimension x (max_order + 1) on first use.
  void taylorCoefficients(int span, const Interval& t, int max_order,
                          Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>& coefficients);

  const BSpline& spline() const { return spline_; }

 private:
  const BSpline& spline_;
  Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic> window_, work_, centre_;
};

}  // namespace contacto::certify
