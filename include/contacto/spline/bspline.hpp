#pragma once
/// \file
/// Vector-valued clamped B-spline of any degree (joint trajectories q(t), contact-force
/// parameters): evaluation by de Boor's algorithm, derivatives, knot spans, basis-function rows
/// for Jacobians, the polynomial piece of a span re-centred at an interval midpoint, and a
/// least-squares fit.
///
/// Conventions: degree p, n control points P_0..P_{n-1} stored as the columns of a d x n
/// matrix, knot vector u_0..u_{n+p} non-decreasing and clamped (u_0 = ... = u_p = t0,
/// u_n = ... = u_{n+p} = t1, t0 < t1), interior knots of multiplicity <= p (the spline is then
/// continuous). S(t) = sum_i N_{i,p}(t) P_i. On a span mu (u_mu <= t < u_{mu+1}) only
/// N_{mu-p..mu, p} are nonzero: the span depends on P_{mu-p}..P_{mu}, which is what makes
/// Jacobians with respect to control points sparse with p+1 blocks.
#include <vector>

#include <Eigen/Core>

namespace contacto {

/// Clamped B-spline curve in R^d.
class BSpline {
 public:
  /// Largest supported degree (basis functions use fixed-size stack buffers: no allocation).
  static constexpr int kMaxDegree = 15;

  /// Validates everything (InputError naming the field): 0 <= degree <= kMaxDegree; knots finite,
  /// non-decreasing, clamped with multiplicity exactly p+1 at both ends, t0 < t1, interior
  /// multiplicity <= p; control_points finite with d >= 1 rows and #knots - p - 1 columns.
  BSpline(int degree, std::vector<double> knots, Eigen::MatrixXd control_points);

  /// Clamped uniform knot vector: p+1 copies of t0, n-p-1 equally spaced interior knots, p+1
  /// copies of t1 (n + p + 1 knots). Needs n >= p + 1 and t0 < t1 (InputError otherwise).
  static std::vector<double> clampedUniformKnots(int degree, int num_control_points, double t0, double t1);

  int degree() const { return p_; }
  int numControlPoints() const { return static_cast<int>(P_.cols()); }
  int dimension() const { return static_cast<int>(P_.rows()); }
  const std::vector<double>& knots() const { return knots_; }
  /// d x n, column i is P_i.
  const Eigen::MatrixXd& controlPoints() const { return P_; }
  /// Replaces the control points (same d x n size, finite; InputError otherwise).
  void setControlPoints(const Eigen::MatrixXd& control_points);
  double t0() const { return knots_.front(); }
  double t1() const { return knots_.back(); }
  /// The distinct knot values, sorted: t0 = b_0 < b_1 < ... < b_last = t1.
  const std::vector<double>& breakpoints() const { return breakpoints_; }

  /// S^{(derivative)}(t) by de Boor's algorithm on the derivative control points (zero beyond
  /// the degree). t must lie in [t0, t1] (NumericError otherwise, also for NaN).
  Eigen::VectorXd evaluate(double t, int derivative = 0) const;
  /// Same value through the basis functions, written into out (size d): allocates nothing.
  void evaluate(double t, int derivative, Eigen::Ref<Eigen::VectorXd> out) const;

  /// Span index mu with knots[mu] <= t < knots[mu+1]; t = t1 maps to the last non-empty span.
  int findSpan(double t) const;
  /// First control point acting on a span: span - p.
  int firstControlPoint(int span) const { return span - p_; }
  /// The non-empty span containing [t_a, t_b] (NumericError if the interval is reversed or
  /// straddles a knot: constraint intervals must lie inside one polynomial piece).
  int spanOfInterval(double t_a, double t_b) const;

  /// The p+1 nonzero basis functions N_{first..first+p, p} at t (or their derivative of the
  /// given order): S^{(r)}(t) = sum_k values[k] P_{first+k}. No allocation if values has size p+1.
  void basisFunctions(double t, int derivative, int& first, Eigen::VectorXd& values) const;

  /// (p+1) x (p+1) matrix M of the polynomial piece of `span` in tau = t - t_center: the
  /// coefficient of tau^j is a_j = sum_k M(j, k) P_{first+k} (first = span - p), i.e.
  /// M(j, k) = N^{(j)}_{first+k}(t_center) / j! using that span's polynomials (t_center may lie
  /// outside the span: the piece is extended). Being linear in P, M is the exact Jacobian of the
  /// Taylor coefficients with respect to the control points.
  Eigen::MatrixXd spanPolynomialMatrix(int span, double t_center) const;
  /// Same, written into M (size (p+1) x (p+1)): allocates nothing.
  void spanPolynomialMatrix(int span, double t_center, Eigen::Ref<Eigen::MatrixXd> M) const;
  /// d x (p+1) coefficients of the same piece: column j is a_j (= P_{first..first+p} M^T).
  Eigen::MatrixXd spanPolynomial(int span, double t_center) const;
  /// Same, written into C (size d x (p+1)): allocates nothing.
  void spanPolynomial(int span, double t_center, Eigen::Ref<Eigen::MatrixXd> C) const;

  /// Least-squares fit on a given knot vector: minimizes
  ///   sum_i ||S(times[i]) - samples.col(i)||^2 + smoothing * integral_{t0}^{t1} ||S^{(s)}(t)||^2 dt
  /// with s = smoothing_derivative (-1: 3, the jerk, for degree >= 3; 2 for degree 2).
  /// InputError when times and samples disagree, a time lies outside [t0, t1] or is not finite,
  /// smoothing < 0, s > degree or s < 1, or the problem is ill-posed (too few samples, or
  /// samples not spread over the spans: the Schoenberg–Whitney condition fails).
  static BSpline fit(int degree, std::vector<double> knots, const std::vector<double>& times,
                     const Eigen::MatrixXd& samples, double smoothing = 0, int smoothing_derivative = -1);

 private:
  /// Basis functions of `span` (given, not searched) at t: values[0..p] (stack buffer).
  void basisOnSpan(int span, double t, int derivative, double* values) const;
  void checkSpan(int span, const char* where) const;

  int p_;
  std::vector<double> knots_;
  Eigen::MatrixXd P_;
  std::vector<double> breakpoints_;
  int last_span_;  // n - 1: the last non-empty span of a clamped knot vector
};

}  // namespace contacto
