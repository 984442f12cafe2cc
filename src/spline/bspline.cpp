#include "contacto/spline/bspline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/core/number_text.hpp"

namespace contacto {

namespace {

std::string num(double v) { return formatDouble(v, "%.17g"); }

std::string idx(const char* name, std::size_t i) { return std::string(name) + "[" + std::to_string(i) + "]"; }

double factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

}  // namespace

BSpline::BSpline(int degree, std::vector<double> knots, Eigen::MatrixXd control_points)
    : p_(degree), knots_(std::move(knots)), P_(std::move(control_points)) {
  const std::string where = "BSpline: ";
  if (p_ < 0 || p_ > kMaxDegree)
    throw InputError(where + "degree = " + std::to_string(p_) + ": expected 0.." + std::to_string(kMaxDegree));
  const std::size_t m = knots_.size();
  if (m < static_cast<std::size_t>(2 * (p_ + 1)))
    throw InputError(where + "knots: " + std::to_string(m) + " values, expected at least 2 (degree + 1) = " +
                     std::to_string(2 * (p_ + 1)) + " for a clamped knot vector");
  for (std::size_t i = 0; i < m; ++i) {
    if (!std::isfinite(knots_[i])) throw InputError(where + idx("knots", i) + " = " + num(knots_[i]) + ": expected a finite number");
    if (i > 0 && knots_[i] < knots_[i - 1])
      throw InputError(where + idx("knots", i) + " = " + num(knots_[i]) + " < " + idx("knots", i - 1) + " = " +
                       num(knots_[i - 1]) + ": expected non-decreasing knots");
  }
  const std::size_t n = m - p_ - 1;
  for (int i = 1; i <= p_; ++i) {
    if (knots_[i] != knots_[0])
      throw InputError(where + idx("knots", i) + " = " + num(knots_[i]) + ": expected a clamped start, the first degree + 1 = " +
                       std::to_string(p_ + 1) + " knots equal to knots[0] = " + num(knots_[0]));
    if (knots_[m - 1 - i] != knots_[m - 1])
      throw InputError(where + idx("knots", m - 1 - i) + " = " + num(knots_[m - 1 - i]) +
                       ": expected a clamped end, the last degree + 1 = " + std::to_string(p_ + 1) +
                       " knots equal to the last knot " + num(knots_[m - 1]));
  }
  if (!(knots_[p_ + 1] > knots_[p_]))
    throw InputError(where + idx("knots", p_ + 1) + " = " + num(knots_[p_ + 1]) +
                     ": expected > knots[0]: multiplicity of the start knot must be exactly degree + 1 (and t0 < t1)");
  if (!(knots_[n] > knots_[n - 1]))
    throw InputError(where + idx("knots", n - 1) + " = " + num(knots_[n - 1]) +
                     ": expected < the last knot: multiplicity of the end knot must be exactly degree + 1");
  // Interior multiplicity <= p keeps the spline continuous (C^(p - multiplicity)); degree 0 is
  // piecewise constant anyway and takes simple interior knots.
  for (std::size_t i = p_ + 1; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && knots_[j + 1] == knots_[i]) ++j;
    const std::size_t mult = j - i + 1;
    if (mult > static_cast<std::size_t>(std::max(p_, 1)))
      throw InputError(where + idx("knots", i) + " = " + num(knots_[i]) + " has interior multiplicity " +
                       std::to_string(mult) + ": expected <= degree = " + std::to_string(p_) + " (1 for degree 0)");
    i = j + 1;
  }
  if (P_.rows() < 1) throw InputError(where + "control_points: 0 rows, expected dimension >= 1");
  if (static_cast<std::size_t>(P_.cols()) != n)
    throw InputError(where + "control_points: " + std::to_string(P_.cols()) + " columns, expected #knots - degree - 1 = " +
                     std::to_string(n));
  setControlPoints(P_);
  last_span_ = static_cast<int>(n) - 1;
  for (double k : knots_)
    if (breakpoints_.empty() || k != breakpoints_.back()) breakpoints_.push_back(k);
}

std::vector<double> BSpline::clampedUniformKnots(int degree, int num_control_points, double t0, double t1) {
  if (degree < 0 || degree > kMaxDegree)
    throw InputError("BSpline::clampedUniformKnots: degree = " + std::to_string(degree) + ": expected 0.." +
                     std::to_string(kMaxDegree));
  if (num_control_points < degree + 1)
    throw InputError("BSpline::clampedUniformKnots: num_control_points = " + std::to_string(num_control_points) +
                     ": expected >= degree + 1 = " + std::to_string(degree + 1));
  if (!std::isfinite(t0) || !std::isfinite(t1) || !(t0 < t1))
    throw InputError("BSpline::clampedUniformKnots: [t0, t1] = [" + num(t0) + ", " + num(t1) +
                     "]: expected finite t0 < t1");
  std::vector<double> k;
  k.reserve(num_control_points + degree + 1);
  k.insert(k.end(), degree + 1, t0);
  const int pieces = num_control_points - degree;
  for (int i = 1; i < pieces; ++i) k.push_back(t0 + (t1 - t0) * i / pieces);
  k.insert(k.end(), degree + 1, t1);
  return k;
}

void BSpline::setControlPoints(const Eigen::MatrixXd& control_points) {
  if (control_points.rows() != P_.rows() || control_points.cols() != P_.cols())
    throw InputError("BSpline::setControlPoints: control_points is " + std::to_string(control_points.rows()) + " x " +
                     std::to_string(control_points.cols()) + ", expected " + std::to_string(P_.rows()) + " x " +
                     std::to_string(P_.cols()));
  for (Eigen::Index j = 0; j < control_points.cols(); ++j)
    for (Eigen::Index i = 0; i < control_points.rows(); ++i)
      if (!std::isfinite(control_points(i, j)))
        throw InputError("BSpline: control_points(" + std::to_string(i) + ", " + std::to_string(j) + ") = " +
                         num(control_points(i, j)) + ": expected a finite number");
  if (&control_points != &P_) P_ = control_points;
}

int BSpline::findSpan(double t) const {
  const double a = t0(), b = t1();
  const double tol = 1e-12 * (b - a);  // rounding of interval ends computed by callers
  if (!(t >= a - tol && t <= b + tol))
    throw NumericError("BSpline: t = " + num(t) + " outside the domain [" + num(a) + ", " + num(b) + "]");
  if (t >= knots_[last_span_ + 1]) return last_span_;
  if (t < knots_[p_ + 1]) return p_;
  // First knot > t among knots[p+1..n]; it exists because knots[n] = t1 > t.
  const auto it = std::upper_bound(knots_.begin() + p_ + 1, knots_.begin() + last_span_ + 2, t);
  return static_cast<int>(it - knots_.begin()) - 1;
}

int BSpline::spanOfInterval(double t_a, double t_b) const {
  if (!(t_a <= t_b))
    throw NumericError("BSpline::spanOfInterval: [" + num(t_a) + ", " + num(t_b) + "]: expected t_a <= t_b");
  const int span = findSpan(0.5 * (t_a + t_b));
  findSpan(t_a);
  findSpan(t_b);
  const double tol = 1e-12 * (t1() - t0());
  if (t_a < knots_[span] - tol || t_b > knots_[span + 1] + tol)
    throw NumericError("BSpline::spanOfInterval: [" + num(t_a) + ", " + num(t_b) + "] straddles a knot of span [" +
                       num(knots_[span]) + ", " + num(knots_[span + 1]) + "]: expected an interval inside one span");
  return span;
}

void BSpline::checkSpan(int span, const char* where) const {
  if (span < p_ || span > last_span_ || !(knots_[span] < knots_[span + 1]))
    throw InputError(std::string("BSpline::") + where + ": span = " + std::to_string(span) +
                     ": expected a non-empty span index in [degree, n - 1] = [" + std::to_string(p_) + ", " +
                     std::to_string(last_span_) + "]");
}

void BSpline::basisOnSpan(int span, double t, int derivative, double* N) const {
  const int p = p_;
  if (derivative > p) {
    std::fill(N, N + p + 1, 0.0);
    return;
  }
  const int q = p - derivative;
  const double* U = knots_.data();
  // Values of the degree-q functions N_{span-q..span, q} by the triangular recurrence (Cox–de
  // Boor in the stable left/right form). Denominators are knot differences u_{span+k+1} -
  // u_{span+1-j+k} > 0 on a non-empty span; t need not lie in the span (polynomial extension).
  std::array<double, kMaxDegree + 1> left{}, right{};
  N[0] = 1.0;
  for (int j = 1; j <= q; ++j) {
    left[j] = t - U[span + 1 - j];
    right[j] = U[span + j] - t;
    double saved = 0.0;
    for (int k = 0; k < j; ++k) {
      const double temp = N[k] / (right[k + 1] + left[j - k]);
      N[k] = saved + right[k + 1] * temp;
      saved = left[j - k] * temp;
    }
    N[j] = saved;
  }
  // Raise the degree back to p, differentiating each time:
  //   N^{(m)}_{i,l} = l (N^{(m-1)}_{i,l-1} / (u_{i+l} - u_i) - N^{(m-1)}_{i+1,l-1} / (u_{i+l+1} - u_{i+1})).
  // Slot k of level l is i = span - l + k; descending k updates in place.
  for (int l = q + 1; l <= p; ++l) {
    for (int k = l; k >= 0; --k) {
      const int i = span - l + k;
      const double a = k >= 1 ? N[k - 1] / (U[i + l] - U[i]) : 0.0;
      const double b = k <= l - 1 ? N[k] / (U[i + l + 1] - U[i + 1]) : 0.0;
      N[k] = l * (a - b);
    }
  }
}

void BSpline::basisFunctions(double t, int derivative, int& first, Eigen::VectorXd& values) const {
  if (derivative < 0) throw InputError("BSpline::basisFunctions: derivative = " + std::to_string(derivative) + ": expected >= 0");
  const int span = findSpan(t);
  first = span - p_;
  if (values.size() != p_ + 1) values.resize(p_ + 1);
  basisOnSpan(span, t, derivative, values.data());
}

Eigen::VectorXd BSpline::evaluate(double t, int derivative) const {
  if (derivative < 0) throw InputError("BSpline::evaluate: derivative = " + std::to_string(derivative) + ": expected >= 0");
  const int mu = findSpan(t);
  const int p = p_;
  if (derivative > p) return Eigen::VectorXd::Zero(P_.rows());
  const double* U = knots_.data();
  Eigen::MatrixXd d = P_.middleCols(mu - p, p + 1);
  // Control points of the r-th derivative (a degree p - r spline on the same knots):
  //   Q^{(l)}_i = (p - l + 1) (Q^{(l-1)}_i - Q^{(l-1)}_{i-1}) / (u_{i+p-l+1} - u_i); slot k is i = mu - p + k.
  for (int l = 1; l <= derivative; ++l)
    for (int k = p; k >= l; --k) {
      const int i = mu - p + k;
      d.col(k) = (p - l + 1) * (d.col(k) - d.col(k - 1)) / (U[i + p - l + 1] - U[i]);
    }
  // de Boor's algorithm for degree q = p - r on span mu, points in slots r..p.
  const int q = p - derivative;
  for (int l = 1; l <= q; ++l)
    for (int k = p; k >= derivative + l; --k) {
      const int i = mu - p + k;
      const double alpha = (t - U[i]) / (U[i + q + 1 - l] - U[i]);
      d.col(k) = (1.0 - alpha) * d.col(k - 1) + alpha * d.col(k);
    }
  return d.col(p);
}

void BSpline::evaluate(double t, int derivative, Eigen::Ref<Eigen::VectorXd> out) const {
  if (derivative < 0) throw InputError("BSpline::evaluate: derivative = " + std::to_string(derivative) + ": expected >= 0");
  if (out.size() != P_.rows())
    throw InputError("BSpline::evaluate: out has size " + std::to_string(out.size()) + ", expected the dimension " +
                     std::to_string(P_.rows()));
  const int span = findSpan(t);
  std::array<double, kMaxDegree + 1> N;
  basisOnSpan(span, t, derivative, N.data());
  out.setZero();
  const int first = span - p_;
  for (int k = 0; k <= p_; ++k) out.noalias() += N[k] * P_.col(first + k);
}

Eigen::MatrixXd BSpline::spanPolynomialMatrix(int span, double t_center) const {
  Eigen::MatrixXd M(p_ + 1, p_ + 1);
  spanPolynomialMatrix(span, t_center, M);
  return M;
}

void BSpline::spanPolynomialMatrix(int span, double t_center, Eigen::Ref<Eigen::MatrixXd> M) const {
  checkSpan(span, "spanPolynomialMatrix");
  if (!std::isfinite(t_center)) throw NumericError("BSpline::spanPolynomialMatrix: t_center = " + num(t_center) + ": expected finite");
  if (M.rows() != p_ + 1 || M.cols() != p_ + 1)
    throw InputError("BSpline::spanPolynomialMatrix: M is " + std::to_string(M.rows()) + " x " + std::to_string(M.cols()) +
                     ", expected (degree + 1) x (degree + 1) = " + std::to_string(p_ + 1) + " x " + std::to_string(p_ + 1));
  std::array<double, kMaxDegree + 1> N;
  // a_j = S^{(j)}(t_center) / j! for the polynomial of this span (its Taylor series is itself).
  for (int j = 0; j <= p_; ++j) {
    basisOnSpan(span, t_center, j, N.data());
    const double inv = 1.0 / factorial(j);
    for (int k = 0; k <= p_; ++k) M(j, k) = N[k] * inv;
  }
}

Eigen::MatrixXd BSpline::spanPolynomial(int span, double t_center) const {
  Eigen::MatrixXd C(P_.rows(), p_ + 1);
  spanPolynomial(span, t_center, C);
  return C;
}

void BSpline::spanPolynomial(int span, double t_center, Eigen::Ref<Eigen::MatrixXd> C) const {
  if (C.rows() != P_.rows() || C.cols() != p_ + 1)
    throw InputError("BSpline::spanPolynomial: C is " + std::to_string(C.rows()) + " x " + std::to_string(C.cols()) +
                     ", expected dimension x (degree + 1) = " + std::to_string(P_.rows()) + " x " + std::to_string(p_ + 1));
  Eigen::Matrix<double, kMaxDegree + 1, kMaxDegree + 1> Mbuf;  // stack buffer: no allocation
  auto M = Mbuf.topLeftCorner(p_ + 1, p_ + 1);
  spanPolynomialMatrix(span, t_center, M);
  C.noalias() = P_.middleCols(span - p_, p_ + 1) * M.transpose();
}

}  // namespace contacto
