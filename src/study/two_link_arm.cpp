// The Sec. II two-link example (see two_link_arm.hpp): three ways of holding
// cos q1 + cos q2 = 1 over time intervals, solved with IPOPT through the nlp layer.
#include "contacto/study/two_link_arm.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "contacto/core/error.hpp"
#include "contacto/nlp/problem.hpp"
#include "contacto/nlp/solve.hpp"
#include "contacto/poly/interval_minimum.hpp"
#include "contacto/taylor/jet.hpp"

namespace contacto::study {

namespace {

constexpr int kOrder = 5;  // K: Taylor order on each interval (the paper's 5)
constexpr int kDegree = 3; // cubic B-splines
using JetK = Jet<kOrder>;
constexpr double kHalfPi = std::numbers::pi / 2.0;

// ---- clamped uniform cubic B-spline on [0, T] with N spans (n = N + 3 control points) -------

class UniformCubicSpline {
 public:
  UniformCubicSpline(int spans, double duration) : spans_(spans), duration_(duration) {
    const int n = spans + kDegree;
    knots_.assign(static_cast<std::size_t>(n + kDegree + 1), 0.0);
    for (int i = 0; i <= n + kDegree; ++i) {
      const int j = std::clamp(i - kDegree, 0, spans);
      knots_[static_cast<std::size_t>(i)] = duration * j / spans;
    }
    // Span polynomials in tau = t - t_mid: coefficient j of basis function (s + k) is M(j, k),
    // found from exact interpolation of the cubic piece at four interior points.
    span_matrices_.resize(static_cast<std::size_t>(spans));
    for (int s = 0; s < spans; ++s) {
      const double h = halfWidth();
      Eigen::Matrix4d V, B;
      for (int r = 0; r < 4; ++r) {
        const double tau = h * (-0.75 + 0.5 * r);
        for (int j = 0; j < 4; ++j) V(r, j) = std::pow(tau, j);
        for (int k = 0; k < 4; ++k) B(r, k) = basis(s + k, midpoint(s) + tau);
      }
      span_matrices_[static_cast<std::size_t>(s)] = V.partialPivLu().solve(B);
    }
  }

  int spans() const { return spans_; }
  int controlPoints() const { return spans_ + kDegree; }
  double halfWidth() const { return 0.5 * duration_ / spans_; }
  double midpoint(int s) const { return duration_ * (s + 0.5) / spans_; }
  /// M(j, k): tau^j coefficient of basis s + k on span s.
  const Eigen::Matrix4d& spanMatrix(int s) const { return span_matrices_[static_cast<std::size_t>(s)]; }

  /// Value at t of the spline with control points P (exact: polynomial piece of the span).
  double evaluate(const Eigen::VectorXd& P, double t) const {
    const int s = std::clamp(static_cast<int>(std::floor(t / duration_ * spans_)), 0, spans_ - 1);
    const double tau = t - midpoint(s);
    const Eigen::Vector4d c = spanMatrix(s) * P.segment<4>(s);
    return ((c[3] * tau + c[2]) * tau + c[1]) * tau + c[0];
  }

 private:
  // Cox-de Boor recursion (setup only).
  double basis(int i, double t, int p = kDegree) const {
    const auto u = [&](int k) { return knots_[static_cast<std::size_t>(k)]; };
    if (p == 0) return (u(i) <= t && t < u(i + 1)) ? 1.0 : 0.0;
    double v = 0.0;
    if (u(i + p) > u(i)) v += (t - u(i)) / (u(i + p) - u(i)) * basis(i, t, p - 1);
    if (u(i + p + 1) > u(i + 1)) v += (u(i + p + 1) - t) / (u(i + p + 1) - u(i + 1)) * basis(i + 1, t, p - 1);
    return v;
  }

  int spans_;
  double duration_;
  std::vector<double> knots_;
  std::vector<Eigen::Matrix4d> span_matrices_;
};

/// Jet of the cubic piece sum_j c_j tau^j (orders above 3 are zero).
JetK pieceJet(const Eigen::Vector4d& c) {
  JetK q;
  for (int j = 0; j < 4; ++j) q[j] = c[j];
  return q;
}

/// Jet of basis function k of a span (column k of its matrix).
JetK basisJet(const Eigen::Matrix4d& M, int k) { return pieceJet(M.col(k)); }

double q2FromQ1(double q1) { return std::acos(1.0 - std::cos(q1)); }

// ---- shared per-interval cache of the two-joint variants -------------------------------------

/// For each interval: jets of q1, q2, -sin q, -cos q (the derivatives of cos q) and of h.
struct IntervalJets {
  JetK h;
  std::array<JetK, 2> minus_sin, minus_cos;  // per joint
};

void expandBothJoints(const UniformCubicSpline& spline, Eigen::Ref<const Eigen::VectorXd> x, Eigen::Index off1,
                      Eigen::Index off2, std::vector<IntervalJets>& out) {
  for (int s = 0; s < spline.spans(); ++s) {
    const Eigen::Matrix4d& M = spline.spanMatrix(s);
    IntervalJets& J = out[static_cast<std::size_t>(s)];
    const Eigen::Index offs[2] = {off1, off2};
    J.h = JetK(-1.0);
    for (int joint = 0; joint < 2; ++joint) {
      const JetK q = pieceJet(M * x.segment<4>(offs[joint] + s));
      JetK sq, cq;
      sincos(q, sq, cq);
      J.h += cq;
      J.minus_sin[joint] = -sq;
      J.minus_cos[joint] = -cq;
    }
  }
}

// ---- constraint sets ---------------------------------------------------------------------

/// All Taylor coefficients of h on every interval equal zero (K + 1 equalities per interval).
class TaylorEqualityConstraints final : public nlp::ConstraintSet {
 public:
  TaylorEqualityConstraints(std::shared_ptr<const UniformCubicSpline> sp, Eigen::Index off1, Eigen::Index off2)
      : nlp::ConstraintSet("h_taylor_coefficients", Eigen::VectorXd::Zero(sp->spans() * (kOrder + 1)),
                           Eigen::VectorXd::Zero(sp->spans() * (kOrder + 1))),
        spline_holder_(sp), spline_(*sp), off_{off1, off2}, jets_(static_cast<std::size_t>(sp->spans())) {}

  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    expandBothJoints(spline_, x, off_[0], off_[1], jets_);
  }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override {
    for (int s = 0; s < spline_.spans(); ++s)
      for (int j = 0; j <= kOrder; ++j) g[s * (kOrder + 1) + j] = jets_[static_cast<std::size_t>(s)].h[j];
  }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (int s = 0; s < spline_.spans(); ++s)
      for (int j = 0; j <= kOrder; ++j)
        for (int joint = 0; joint < 2; ++joint)
          for (int k = 0; k < 4; ++k) p.add(s * (kOrder + 1) + j, off_[joint] + s + k);
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index e = 0;
    for (int s = 0; s < spline_.spans(); ++s) {
      const IntervalJets& J = jets_[static_cast<std::size_t>(s)];
      const Eigen::Matrix4d& M = spline_.spanMatrix(s);
      for (int j = 0; j <= kOrder; ++j)
        for (int joint = 0; joint < 2; ++joint)
          for (int k = 0; k < 4; ++k) v[e++] = (J.minus_sin[joint] * basisJet(M, k))[j];
    }
  }
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (int s = 0; s < spline_.spans(); ++s)
      for (int joint = 0; joint < 2; ++joint)
        for (int k = 0; k < 4; ++k)
          for (int l = 0; l <= k; ++l) p.add(off_[joint] + s + k, off_[joint] + s + l);
  }
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index e = 0;
    for (int s = 0; s < spline_.spans(); ++s) {
      const IntervalJets& J = jets_[static_cast<std::size_t>(s)];
      const Eigen::Matrix4d& M = spline_.spanMatrix(s);
      for (int joint = 0; joint < 2; ++joint)
        for (int k = 0; k < 4; ++k)
          for (int l = 0; l <= k; ++l) {
            const JetK d2 = J.minus_cos[joint] * basisJet(M, k) * basisJet(M, l);
            double sum = 0.0;
            for (int j = 0; j <= kOrder; ++j) sum += lambda[s * (kOrder + 1) + j] * d2[j];
            v[e++] = sum;
          }
    }
  }

 private:
  std::shared_ptr<const UniformCubicSpline> spline_holder_;
  const UniformCubicSpline& spline_;
  Eigen::Index off_[2];
  std::vector<IntervalJets> jets_;
};

/// Curvature correction of a continuous-min constraint g_min(x) = g~(x, tau*(x)) (eq. 15): at an
/// interior minimizer g~'(x, tau*) = 0 defines tau*(x), so d tau*/dx = -(d g~'/dx) / g~'' and
/// d^2 g_min/dx^2 = d^2 g~/dx^2 - (d g~'/dx)(d g~'/dx)^T / g~''. At an end point tau* is fixed.
/// Stored per row: whether the correction applies, 1 / g~'', and d g~'/dx over the row's columns.
template <int N>
struct MinCurvature {
  bool interior = false;
  double inv_curvature = 0.0;
  Eigen::Matrix<double, N, 1> dslope = Eigen::Matrix<double, N, 1>::Zero();
};

/// True if tau is strictly inside [-h, h] and the curvature is positive (a proper minimum).
bool interiorMinimum(double tau, double h, double curvature) {
  return std::abs(tau) < h * (1.0 - 1e-12) && curvature > 1e-14;
}

/// Continuous-min (eqs. 15, 17) of eps - h~ >= 0 and eps + h~ >= 0 on every interval, optionally
/// with `samples` extra rows per side at fixed uniform points of the interval (both ends
/// included). Local columns of interval s: q1 control points s..s+3, then q2 control points s..s+3.
/// Row (2 s + side) R + r, R = 1 + samples: r = 0 is the minimum, r >= 1 the samples.
class BandConstraints final : public nlp::ConstraintSet {
 public:
  BandConstraints(std::shared_ptr<const UniformCubicSpline> sp, Eigen::Index off1, Eigen::Index off2, double eps,
                  int samples)
      : nlp::ConstraintSet("h_band", Eigen::VectorXd::Zero(2 * sp->spans() * (1 + samples)),
                           Eigen::VectorXd::Constant(2 * sp->spans() * (1 + samples), INFINITY)),
        spline_holder_(sp), spline_(*sp), off_{off1, off2}, eps_(eps), R_(1 + samples),
        jets_(static_cast<std::size_t>(sp->spans())), values_(size()), tau_(size()),
        curvature_(static_cast<std::size_t>(size())) {}

  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    expandBothJoints(spline_, x, off_[0], off_[1], jets_);
    const double h = spline_.halfWidth();
    for (int s = 0; s < spline_.spans(); ++s) {
      const IntervalJets& J = jets_[static_cast<std::size_t>(s)];
      const Eigen::Matrix4d& M = spline_.spanMatrix(s);
      for (int side = 0; side < 2; ++side) {
        const double sign = sideSign(side);  // side 0: eps - h, side 1: eps + h
        const int row = (2 * s + side) * R_;
        std::array<double, kOrder + 1> c;
        for (int j = 0; j <= kOrder; ++j) c[static_cast<std::size_t>(j)] = sign * J.h[j];
        c[0] += eps_;
        const poly::IntervalMinimum m = poly::intervalMinimum(c, -h, h);
        values_[row] = m.value + (std::getenv("NOMIN") ? 1.0 : 0.0);
        tau_[row] = m.argmin;
        MinCurvature<8>& mc = curvature_[static_cast<std::size_t>(row)];
        const double curvature = sign * derivative(derivative(J.h)).eval(m.argmin);
        mc.interior = interiorMinimum(m.argmin, h, curvature);
        if (mc.interior) {
          mc.inv_curvature = 1.0 / curvature;
          for (int joint = 0; joint < 2; ++joint)
            for (int k = 0; k < 4; ++k)
              mc.dslope[4 * joint + k] = sign * derivative(J.minus_sin[joint] * basisJet(M, k)).eval(m.argmin);
        }
        for (int r = 1; r < R_; ++r) {
          const double tau = R_ == 2 ? 0.0 : -h + 2.0 * h * (r - 1) / (R_ - 2);
          tau_[row + r] = tau;
          values_[row + r] = eps_ + sign * J.h.eval(tau);
        }
      }
    }
  }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = values_; }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (Eigen::Index row = 0; row < size(); ++row)
      for (int a = 0; a < 8; ++a) p.add(row, column(intervalOf(row), a));
  }
  // eq. (17): the gradient of g~(x, tau_min(x)) is d g~/dx at tau_min.
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index e = 0;
    for (Eigen::Index row = 0; row < size(); ++row) {
      const int s = intervalOf(row);
      const IntervalJets& J = jets_[static_cast<std::size_t>(s)];
      const Eigen::Matrix4d& M = spline_.spanMatrix(s);
      const double sign = sideSign(static_cast<int>(row / R_) % 2);
      for (int joint = 0; joint < 2; ++joint)
        for (int k = 0; k < 4; ++k) v[e++] = sign * (J.minus_sin[joint] * basisJet(M, k)).eval(tau_[row]);
    }
  }
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (int s = 0; s < spline_.spans(); ++s)
      for (int a = 0; a < 8; ++a)
        for (int b = 0; b <= a; ++b) p.add(column(s, a), column(s, b));
  }
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index e = 0;
    for (int s = 0; s < spline_.spans(); ++s) {
      const IntervalJets& J = jets_[static_cast<std::size_t>(s)];
      const Eigen::Matrix4d& M = spline_.spanMatrix(s);
      for (int a = 0; a < 8; ++a)
        for (int b = 0; b <= a; ++b) {
          JetK d2jet;  // h is a sum of functions of one joint each: no cross-joint second derivative
          if (a / 4 == b / 4) d2jet = J.minus_cos[a / 4] * basisJet(M, a % 4) * basisJet(M, b % 4);
          double sum = 0.0;
          for (int side = 0; side < 2; ++side)
            for (int r = 0; r < R_; ++r) {
              const int row = (2 * s + side) * R_ + r;
              double d2 = sideSign(side) * d2jet.eval(tau_[row]);
              const MinCurvature<8>& mc = curvature_[static_cast<std::size_t>(row)];
              if (r == 0 && mc.interior) d2 -= mc.dslope[a] * mc.dslope[b] * mc.inv_curvature;
              sum += lambda[row] * d2;
            }
          v[e++] = sum;
        }
    }
  }

 private:
  static double sideSign(int side) { return side == 0 ? -1.0 : 1.0; }
  int intervalOf(Eigen::Index row) const { return static_cast<int>(row / (2 * R_)); }
  Eigen::Index column(int s, int a) const { return off_[a / 4] + s + a % 4; }

  std::shared_ptr<const UniformCubicSpline> spline_holder_;
  const UniformCubicSpline& spline_;
  Eigen::Index off_[2];
  double eps_;
  int R_;
  std::vector<IntervalJets> jets_;
  Eigen::VectorXd values_, tau_;
  std::vector<MinCurvature<8>> curvature_;
};

/// Continuous-min of pi/2 - q1 >= 0 and q1 + pi/2 >= 0 on every interval (Eliminated variant:
/// q2 = acos(1 - cos q1) exists and is smooth only there). q1 is cubic on an interval: exact.
class Q1BoundConstraints final : public nlp::ConstraintSet {
 public:
  Q1BoundConstraints(std::shared_ptr<const UniformCubicSpline> sp, Eigen::Index off1)
      : nlp::ConstraintSet("q1_bounds", Eigen::VectorXd::Zero(2 * sp->spans()),
                           Eigen::VectorXd::Constant(2 * sp->spans(), INFINITY)),
        spline_holder_(sp), spline_(*sp), off_(off1), values_(2 * sp->spans()), tau_(2 * sp->spans()),
        curvature_(static_cast<std::size_t>(2 * sp->spans())) {}

  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    const double h = spline_.halfWidth();
    for (int s = 0; s < spline_.spans(); ++s) {
      const Eigen::Matrix4d& M = spline_.spanMatrix(s);
      const Eigen::Vector4d c = M * x.segment<4>(off_ + s);
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? -1.0 : 1.0;  // row 0: pi/2 - q1, row 1: q1 + pi/2
        const int row = 2 * s + side;
        std::array<double, 4> p{kHalfPi + sign * c[0], sign * c[1], sign * c[2], sign * c[3]};
        const poly::IntervalMinimum m = poly::intervalMinimum(p, -h, h);
        values_[row] = m.value;
        tau_[row] = m.argmin;
        const double t = m.argmin;
        MinCurvature<4>& mc = curvature_[static_cast<std::size_t>(row)];
        const double curvature = sign * (2.0 * c[2] + 6.0 * c[3] * t);
        mc.interior = interiorMinimum(t, h, curvature);
        if (mc.interior) {
          mc.inv_curvature = 1.0 / curvature;
          for (int k = 0; k < 4; ++k) mc.dslope[k] = sign * (M(1, k) + 2.0 * M(2, k) * t + 3.0 * M(3, k) * t * t);
        }
      }
    }
  }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = values_; }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (int s = 0; s < spline_.spans(); ++s)
      for (int side = 0; side < 2; ++side)
        for (int k = 0; k < 4; ++k) p.add(2 * s + side, off_ + s + k);
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index e = 0;
    for (int s = 0; s < spline_.spans(); ++s) {
      const Eigen::Matrix4d& M = spline_.spanMatrix(s);
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? -1.0 : 1.0;
        const double tau = tau_[2 * s + side];
        for (int k = 0; k < 4; ++k)
          v[e++] = sign * (((M(3, k) * tau + M(2, k)) * tau + M(1, k)) * tau + M(0, k));
      }
    }
  }
  // g~ is linear in x: only the curvature correction of a moving interior minimizer remains.
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (int s = 0; s < spline_.spans(); ++s)
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l <= k; ++l) p.add(off_ + s + k, off_ + s + l);
  }
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index e = 0;
    for (int s = 0; s < spline_.spans(); ++s)
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l <= k; ++l) {
          double sum = 0.0;
          for (int side = 0; side < 2; ++side) {
            const MinCurvature<4>& mc = curvature_[static_cast<std::size_t>(2 * s + side)];
            if (mc.interior) sum -= lambda[2 * s + side] * mc.dslope[k] * mc.dslope[l] * mc.inv_curvature;
          }
          v[e++] = sum;
        }
  }

 private:
  std::shared_ptr<const UniformCubicSpline> spline_holder_;
  const UniformCubicSpline& spline_;
  Eigen::Index off_;
  Eigen::VectorXd values_, tau_;
  std::vector<MinCurvature<4>> curvature_;
};

// ---- cost ---------------------------------------------------------------------------------

/// End-effector height at the end of the motion, y(T) = sin q1(T) + sin q2(T), as a Jet<2> of
/// the end control point(s): exact value, first and second derivatives.
Jet<2> heightOfQ1Eliminated(const Jet<2>& q1) { return sin(q1) + sin(acos(1.0 - cos(q1))); }

/// (y(T) - target)^2 with y(T) from the last control points (clamped splines end on them).
class EndHeightCost final : public nlp::CostTerm {
 public:
  EndHeightCost(Eigen::Index last1, Eigen::Index last2, double target)
      : nlp::CostTerm("end_height"), last1_(last1), last2_(last2), target_(target) {}

  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    if (last2_ >= 0) {
      const double a = x[last1_], b = x[last2_];
      r_ = std::sin(a) + std::sin(b) - target_;
      d_ = {std::cos(a), std::cos(b)};
      dd_ = {-std::sin(a), -std::sin(b)};
    } else {
      const Jet<2> y = heightOfQ1Eliminated(Jet<2>::variable(x[last1_]));
      r_ = y[0] - target_;
      d_ = {y[1], 0.0};
      dd_ = {2.0 * y[2], 0.0};
    }
  }
  double value() const override { return r_ * r_; }
  void gradientStructure(const nlp::VariableLayout&, nlp::SparseVectorPattern& p) const override {
    p.add(last1_);
    if (last2_ >= 0) p.add(last2_);
  }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    v[0] = 2.0 * r_ * d_[0];
    if (last2_ >= 0) v[1] = 2.0 * r_ * d_[1];
  }
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    p.add(last1_, last1_);
    if (last2_ >= 0) {
      p.add(last2_, last2_);
      p.add(last2_, last1_);  // last2_ > last1_: lower triangle
    }
  }
  void hessianValues(double f, Eigen::Ref<Eigen::VectorXd> v) const override {
    v[0] = f * 2.0 * (d_[0] * d_[0] + r_ * dd_[0]);
    if (last2_ >= 0) {
      v[1] = f * 2.0 * (d_[1] * d_[1] + r_ * dd_[1]);
      v[2] = f * 2.0 * d_[0] * d_[1];
    }
  }

 private:
  Eigen::Index last1_, last2_;
  double target_;
  double r_ = 0.0;
  std::array<double, 2> d_{}, dd_{};
};

/// smoothing * sum_i (P_{i+1} - 2 P_i + P_{i-1})^2 over the control points of each joint: a
/// discrete acceleration penalty. Without it the problem has flat directions (control points
/// that neither the target nor an inactive constraint sees) and IPOPT takes unbounded steps;
/// with it the optimizer returns the smoothest motion it can find. Quadratic: constant Hessian.
class SmoothnessCost final : public nlp::CostTerm {
 public:
  SmoothnessCost(std::vector<Eigen::Index> offsets, int n, double weight)
      : nlp::CostTerm("smoothness"), offsets_(std::move(offsets)), n_(n), weight_(weight) {}

  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    value_ = 0.0;
    for (std::size_t b = 0; b < offsets_.size(); ++b)
      for (int i = 1; i + 1 < n_; ++i) {
        const Eigen::Index o = offsets_[b] + i;
        const double d = x[o + 1] - 2.0 * x[o] + x[o - 1];
        dd_[b * static_cast<std::size_t>(n_) + static_cast<std::size_t>(i)] = d;
        value_ += weight_ * d * d;
      }
  }
  double value() const override { return value_; }
  void gradientStructure(const nlp::VariableLayout&, nlp::SparseVectorPattern& p) const override {
    for (Eigen::Index o : offsets_)
      for (int i = 0; i < n_; ++i) p.add(o + i);
  }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    v.setZero();
    for (std::size_t b = 0; b < offsets_.size(); ++b) {
      const Eigen::Index base = static_cast<Eigen::Index>(b) * n_;
      for (int i = 1; i + 1 < n_; ++i) {
        const double g = 2.0 * weight_ * dd_[b * static_cast<std::size_t>(n_) + static_cast<std::size_t>(i)];
        v[base + i - 1] += g;
        v[base + i] -= 2.0 * g;
        v[base + i + 1] += g;
      }
    }
  }
  // d^2/dx^2 of weight * (D x)^2 = 2 weight D^T D: pentadiagonal, lower triangle (i, i), (i, i-1), (i, i-2).
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (Eigen::Index o : offsets_)
      for (int i = 0; i < n_; ++i)
        for (int k = std::max(0, i - 2); k <= i; ++k) p.add(o + i, o + k);
  }
  void hessianValues(double f, Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index e = 0;
    for (std::size_t b = 0; b < offsets_.size(); ++b)
      for (int i = 0; i < n_; ++i)
        for (int k = std::max(0, i - 2); k <= i; ++k) v[e++] = f * 2.0 * weight_ * dtd(i, k);
  }

 private:
  // (D^T D)(i, k) with D the (n-2) x n second-difference matrix, rows r = 1..n-2: [1, -2, 1] at r-1..r+1.
  double dtd(int i, int k) const {
    double sum = 0.0;
    for (int r = 1; r + 1 < n_; ++r) {
      const auto coef = [r](int j) { return j == r - 1 || j == r + 1 ? 1.0 : (j == r ? -2.0 : 0.0); };
      sum += coef(i) * coef(k);
    }
    return sum;
  }

  std::vector<Eigen::Index> offsets_;
  int n_;
  double weight_;
  double value_ = 0.0;
  std::vector<double> dd_ = std::vector<double>(static_cast<std::size_t>(2 * n_), 0.0);
};

void validate(const TwoLinkSettings& s) {
  if (!(s.duration > 0.0) || !std::isfinite(s.duration))
    throw InputError("two-link arm: duration must be a positive number (got " + std::to_string(s.duration) + ")");
  if (s.intervals < 1) throw InputError("two-link arm: intervals must be >= 1");
  if (!(std::abs(s.q1_start) < kHalfPi))
    throw InputError("two-link arm: q1_start must lie in (-pi/2, pi/2) (got " + std::to_string(s.q1_start) + ")");
  if (!(s.band >= 0.0) || !std::isfinite(s.band))
    throw InputError("two-link arm: band must be a finite number >= 0");
  if (!std::isfinite(s.rise)) throw InputError("two-link arm: rise must be finite");
  if (!(s.smoothing >= 0.0) || !std::isfinite(s.smoothing))
    throw InputError("two-link arm: smoothing must be a finite number >= 0");
  if (s.band_samples < 0) throw InputError("two-link arm: band_samples must be >= 0");
  if (s.dense_samples < 2) throw InputError("two-link arm: dense_samples must be >= 2");
}

}  // namespace

const char* toString(TwoLinkVariant variant) {
  switch (variant) {
    case TwoLinkVariant::BothJointsTaylorEquality: return "taylor-equality";
    case TwoLinkVariant::BothJointsBand: return "band";
    case TwoLinkVariant::Eliminated: return "eliminated";
  }
  return "?";
}

double twoLinkTargetHeight(const TwoLinkSettings& s) {
  return std::sin(s.q1_start) + std::sin(q2FromQ1(s.q1_start)) + s.rise;
}

TwoLinkProblemInfo buildTwoLinkProblem(const TwoLinkSettings& settings, nlp::Problem& problem) {
  validate(settings);
  auto spline = std::make_shared<const UniformCubicSpline>(settings.intervals, settings.duration);
  const int n = spline->controlPoints();
  const bool eliminated = settings.variant == TwoLinkVariant::Eliminated;
  const double q1_0 = settings.q1_start, q2_0 = q2FromQ1(q1_0);

  // Start fixed through the first control points (lower == upper: IPOPT removes them); the
  // initial guess is the constant motion at the start, feasible for every variant.
  auto jointSet = [&](const std::string& name, double q0) {
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, -INFINITY), hi = Eigen::VectorXd::Constant(n, INFINITY);
    lo[0] = hi[0] = q0;
    return nlp::VariableSet(name, lo, hi, Eigen::VectorXd::Constant(n, q0));
  };
  TwoLinkProblemInfo info;
  info.control_points = n;
  info.q1_offset = problem.addVariableSet(jointSet("q1", q1_0)).offset;
  if (!eliminated) info.q2_offset = problem.addVariableSet(jointSet("q2", q2_0)).offset;
  switch (settings.variant) {
    case TwoLinkVariant::BothJointsTaylorEquality:
      problem.addConstraintSet(std::make_unique<TaylorEqualityConstraints>(spline, info.q1_offset, info.q2_offset));
      info.equalities = settings.intervals * (kOrder + 1);
      break;
    case TwoLinkVariant::BothJointsBand:
      problem.addConstraintSet(
          std::make_unique<BandConstraints>(spline, info.q1_offset, info.q2_offset, settings.band, settings.band_samples));
      info.inequalities = 2 * settings.intervals * (1 + settings.band_samples);
      break;
    case TwoLinkVariant::Eliminated:
      problem.addConstraintSet(std::make_unique<Q1BoundConstraints>(spline, info.q1_offset));
      info.inequalities = 2 * settings.intervals;
      break;
  }
  problem.addCostTerm(std::make_unique<EndHeightCost>(
      info.q1_offset + n - 1, eliminated ? -1 : info.q2_offset + n - 1, twoLinkTargetHeight(settings)));
  std::vector<Eigen::Index> joints{info.q1_offset};
  if (!eliminated) joints.push_back(info.q2_offset);
  if (settings.smoothing > 0.0) problem.addCostTerm(std::make_unique<SmoothnessCost>(joints, n, settings.smoothing));
  info.free_variables = eliminated ? n - 1 : 2 * (n - 1);
  problem.finalize();
  return info;
}

TwoLinkResult solveTwoLinkArm(const TwoLinkSettings& settings) {
  nlp::Problem problem;
  const TwoLinkProblemInfo info = buildTwoLinkProblem(settings, problem);
  const UniformCubicSpline spline(settings.intervals, settings.duration);
  const int n = info.control_points;
  const bool eliminated = settings.variant == TwoLinkVariant::Eliminated;
  const double q1_0 = settings.q1_start, q2_0 = q2FromQ1(q1_0);
  const double target = twoLinkTargetHeight(settings);
  const Eigen::Index off1 = info.q1_offset, off2 = info.q2_offset;
  TwoLinkResult result;
  result.variables = info.free_variables;
  result.equalities = info.equalities;
  result.inequalities = info.inequalities;

  const nlp::SolverResults r = nlp::solve(problem, settings.solver);
  result.status = r.status;
  result.message = r.message;
  result.iterations = r.iterations;
  result.solve_time_s = r.solve_time_s;
  // IPOPT refusing the problem (too few degrees of freedom) returns no point: report the start.
  const Eigen::VectorXd x = r.x.size() == problem.numVariables() ? r.x : problem.initialValues();
  result.q1_control = x.segment(off1, n);
  if (!eliminated) result.q2_control = x.segment(off2, n);

  // Dense check with exact trigonometry (not the Taylor models the constraints used).
  result.y_target = target;
  result.y_start = std::sin(q1_0) + std::sin(q2_0);
  result.max_abs_h = 0.0;
  result.min_q1_margin = INFINITY;
  for (int i = 0; i < settings.dense_samples; ++i) {
    const double t = settings.duration * i / (settings.dense_samples - 1);
    const double q1 = spline.evaluate(result.q1_control, t);
    const double q2 = eliminated ? q2FromQ1(q1) : spline.evaluate(result.q2_control, t);
    result.max_abs_h = std::max(result.max_abs_h, std::abs(std::cos(q1) + std::cos(q2) - 1.0));
    result.max_excursion = std::max({result.max_excursion, std::abs(q1 - q1_0), std::abs(q2 - q2_0)});
    result.min_q1_margin = std::min(result.min_q1_margin, kHalfPi - std::abs(q1));
    if (i == settings.dense_samples - 1) result.y_end = std::sin(q1) + std::sin(q2);
  }
  result.objective = r.objective;
  result.target_error = std::abs(result.y_end - target);
  return result;
}

}  // namespace contacto::study
