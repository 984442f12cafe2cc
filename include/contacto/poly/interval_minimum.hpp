#pragma once
// Minimum of a polynomial on [a, b] (paper Sec. IV, eqs. 14-15): the minimum of a polynomial on a
// closed interval is attained at an end point or at a real critical point (root of p') inside.
#include <span>

#include "contacto/poly/roots.hpp"

namespace contacto::poly {

/// Which stationary candidates criticalPoints() reports.
enum class CriticalSet {
  Real,                  ///< real roots of p' in [a, b]
  RealAndComplexParts,   ///< also the real parts of complex roots of p' lying in [a, b]
                         ///< (the paper's backup variant, Sec. IV last paragraph)
};

/// Same candidates as roots of p' in t: real ones (im == 0) and, with RealAndComplexParts, the
/// complex pairs (re +- i im) whose real part lies in [a, b]; sorted by re, at most c.size() - 2
/// entries (if the real isolation and the closed form disagree on the count, real ones win).
/// Used by the continuous-critical formulation, which differentiates the complex roots.
int criticalRoots(std::span<const double> c, double a, double b, std::span<Root> out,
                  CriticalSet which = CriticalSet::RealAndComplexParts);

/// Minimum value and a point where it is attained.
struct IntervalMinimum {
  double value;
  double argmin;
};

/// Critical points of p in [a, b], ascending, polished by Newton on p' (real ones). out.size()
/// must be >= max(c.size() - 2, 0) (the number of roots of p', pairs counted once).
/// Returns the count. Throws NumericError on NaN/Inf coefficients or a bad interval.
int criticalPoints(std::span<const double> c, double a, double b, std::span<double> out,
                   CriticalSet which = CriticalSet::Real);

/// min over t in [a, b] of p(t), with an argmin. Candidates: a, b, and the real roots of p' in
/// [a, b], isolated robustly (detail::realRootsIn on the interval mapped to [-1, 1], then Newton
/// on p'), so tiny leading coefficients (Taylor-like data) and far roots do no harm. A root of p'
/// without sign change (no extremum) may be skipped: it cannot be the minimizer. Ties keep the
/// first candidate in the order a, b, ascending critical points. No allocation; throws
/// NumericError on NaN/Inf coefficients or a bad interval.
IntervalMinimum intervalMinimum(std::span<const double> c, double a, double b);

}  // namespace contacto::poly
