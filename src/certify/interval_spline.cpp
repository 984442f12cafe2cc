#include "contacto/certify/interval_spline.hpp"

#include <string>

#include "contacto/core/error.hpp"

namespace contacto::certify {

IntervalSplineExpansion::IntervalSplineExpansion(const BSpline& spline) : spline_(spline) {}

void IntervalSplineExpansion::taylorCoefficients(int span, const Interval& t, int max_order,
                                                 Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>& out) {
  const int p = spline_.degree();
  const int dim = spline_.dimension();
  const std::vector<double>& u = spline_.knots();
  if (span < p || span >= spline_.numControlPoints() || !(u[static_cast<std::size_t>(span)] < u[static_cast<std::size_t>(span + 1)]))
    throw NumericError("IntervalSplineExpansion: span " + std::to_string(span) + " is not a non-empty knot span");
  const int first = span - p;
  if (out.rows() != dim || out.cols() != max_order + 1) out.resize(dim, max_order + 1);
  if (!t.isPoint()) {
    // An interval of expansion points: de Boor at an interval argument would return the hull of
    // the (derivative) control polygon, far wider than the range when t covers the whole span.
    // Instead the centred form: the enclosed coefficients a_m at the point c = mid(t), then
    // S^(j)(c + s)/j! = sum_{m >= j} binom(m, j) a_m s^(m - j) by Horner over s in t - c.
    const double c = t.mid();
    taylorCoefficients(span, Interval(c), p, centre_);
    const Interval s = t - c;
    for (int j = 0; j <= max_order; ++j) {
      if (j > p) {
        for (int d = 0; d < dim; ++d) out(d, j) = Interval(0.0);
        continue;
      }
      for (int d = 0; d < dim; ++d) {
        Interval r(0.0);
        for (int m = p; m >= j; --m) {
          double binom = 1.0;  // binom(m, j), exact for these small integers
          for (int i = 0; i < j; ++i) binom = binom * (m - i) / (i + 1);
          r = r * s + centre_(d, m) * binom;
        }
        out(d, j) = r;
      }
    }
    return;
  }
  // window_(d, k) = control point first + k; work_ holds the derivative control points.
  window_.resize(dim, p + 1);
  work_.resize(dim, p + 1);
  const Eigen::MatrixXd& P = spline_.controlPoints();
  for (int k = 0; k <= p; ++k)
    for (int d = 0; d < dim; ++d) window_(d, k) = Interval(P(d, first + k));
  auto knot = [&](int i) { return u[static_cast<std::size_t>(i)]; };
  double factorial = 1.0;
  for (int r = 0; r <= max_order; ++r) {
    if (r > 0) factorial *= r;
    if (r > p) {
      for (int d = 0; d < dim; ++d) out(d, r) = Interval(0.0);
      continue;
    }
    // Derivative control points of order r in window_ columns r..p (in place, from the top):
    // Q^(r)_k = (p - r + 1) (Q^(r-1)_k - Q^(r-1)_{k-1}) / (u_{first+k+p-r+1} - u_{first+k}).
    if (r > 0)
      for (int k = p; k >= r; --k) {
        const Interval scale = Interval(static_cast<double>(p - r + 1)) / (Interval(knot(first + k + p - r + 1)) - knot(first + k));
        for (int d = 0; d < dim; ++d) window_(d, k) = (window_(d, k) - window_(d, k - 1)) * scale;
      }
    // de Boor of degree q = p - r on the control points k = r..p (original indices first + k).
    const int q = p - r;
    for (int k = r; k <= p; ++k)
      for (int d = 0; d < dim; ++d) work_(d, k) = window_(d, k);
    for (int level = 1; level <= q; ++level)
      for (int k = p; k >= r + level; --k) {
        const int i = first + k;
        const Interval alpha = (t - knot(i)) / (Interval(knot(i + q + 1 - level)) - knot(i));
        for (int d = 0; d < dim; ++d) work_(d, k) = work_(d, k - 1) + alpha * (work_(d, k) - work_(d, k - 1));
      }
    for (int d = 0; d < dim; ++d) out(d, r) = work_(d, p) / factorial;
  }
}

}  // namespace contacto::certify
