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

#include "contacto/constraints/formulation.hpp"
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

/// "g~(x, tau) >= 0 on every interval" through a formulation of the constraints layer (Sec. IV):
/// per interval, `sides` constraint polynomials g~_side whose K + 1 Taylor coefficients and their
/// Jacobian over the interval's `local` columns are filled by the derived class (fill()); the
/// formulation turns each into constraintsPerInterval() rows. The Hessian of the Lagrangian uses
/// the formulation's value weights: sum_r lambda_r sum_j W(r, j) d^2 coef_j / dx^2 (exact for
/// sampled and hull; for the continuous formulations the term from a moving minimizer is omitted,
/// as documented in constraints/formulation.hpp).
template <int Local>
class IntervalFormulationConstraints : public nlp::ConstraintSet {
 public:
  using LocalMatrix = Eigen::Matrix<double, kOrder + 1, Local>;

  IntervalFormulationConstraints(std::string name, std::shared_ptr<const UniformCubicSpline> sp, int sides,
                                 const constraints::FormulationSettings& fs)
      : IntervalFormulationConstraints(name, sp, sides, constraints::makeFormulation(fs)) {}

 protected:
  /// Coefficients (K + 1) and Jacobian ((K + 1) x Local) of g~_side on interval s, and the
  /// interval's local columns (global indices, ascending).
  virtual void fill(int s, int side, std::array<double, kOrder + 1>& coef, LocalMatrix& dcoef) const = 0;
  /// d^2 coef_j / (dx_a dx_b) for local columns a >= b, interval s, side: added into d2 (K + 1).
  virtual void secondDerivative(int s, int side, int a, int b, JetK& d2) const = 0;
  virtual Eigen::Index column(int s, int a) const = 0;
  /// Called by setVariables before fill() (cache per-iterate expansions).
  virtual void expand(Eigen::Ref<const Eigen::VectorXd> x) = 0;

  const UniformCubicSpline& spline() const { return *spline_; }

 public:
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    expand(x);
    const double h = spline_->halfWidth();
    std::array<double, kOrder + 1> coef;
    LocalMatrix dcoef;
    for (int s = 0; s < spline_->spans(); ++s)
      for (int side = 0; side < sides_; ++side) {
        fill(s, side, coef, dcoef);
        const int block = s * sides_ + side;
        constraints::IntervalWeights& w = weights_[static_cast<std::size_t>(block)];
        formulation_->evaluate(-h, h, coef, dcoef, std::span<double>(values_.data() + block * R_, R_),
                               std::span<double>(jacobian_.data() + block * R_ * Local, R_ * Local), w);
      }
  }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = values_; }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (int s = 0; s < spline_->spans(); ++s)
      for (int side = 0; side < sides_; ++side)
        for (int r = 0; r < R_; ++r)
          for (int a = 0; a < Local; ++a) p.add((s * sides_ + side) * R_ + r, column(s, a));
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override { v = jacobian_; }
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (int s = 0; s < spline_->spans(); ++s)
      for (int a = 0; a < Local; ++a)
        for (int b = 0; b <= a; ++b) p.add(column(s, a), column(s, b));
  }
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index e = 0;
    for (int s = 0; s < spline_->spans(); ++s)
      for (int a = 0; a < Local; ++a)
        for (int b = 0; b <= a; ++b) {
          double sum = 0.0;
          for (int side = 0; side < sides_; ++side) {
            JetK d2;
            secondDerivative(s, side, a, b, d2);
            const int block = s * sides_ + side;
            const Eigen::MatrixXd& W = weights_[static_cast<std::size_t>(block)].value;
            for (int r = 0; r < R_; ++r) {
              double wr = 0.0;
              for (int j = 0; j <= kOrder; ++j) wr += W(r, j) * d2[j];
              sum += lambda[block * R_ + r] * wr;
            }
          }
          v[e++] = sum;
        }
  }

 private:
  IntervalFormulationConstraints(const std::string& name, std::shared_ptr<const UniformCubicSpline> sp, int sides,
                                 std::unique_ptr<constraints::IntervalFormulation> f)
      : nlp::ConstraintSet(name, Eigen::VectorXd::Zero(sp->spans() * sides * f->constraintsPerInterval()),
                           Eigen::VectorXd::Constant(sp->spans() * sides * f->constraintsPerInterval(), INFINITY)),
        spline_(std::move(sp)), sides_(sides), R_(f->constraintsPerInterval()), formulation_(std::move(f)),
        values_(size()), jacobian_(size() * Local) {
    for (int i = 0; i < spline_->spans() * sides_; ++i) weights_.push_back(formulation_->makeWeights());
  }

  std::shared_ptr<const UniformCubicSpline> spline_;
  int sides_;
  int R_;
  std::unique_ptr<constraints::IntervalFormulation> formulation_;
  std::vector<constraints::IntervalWeights> weights_;
  Eigen::VectorXd values_, jacobian_;
};

/// eps - h~ >= 0 (side 0) and eps + h~ >= 0 (side 1) on every interval. Local columns of interval
/// s: q1 control points s..s+3, then q2 control points s..s+3.
class BandConstraints final : public IntervalFormulationConstraints<8> {
 public:
  BandConstraints(std::shared_ptr<const UniformCubicSpline> sp, Eigen::Index off1, Eigen::Index off2, double eps,
                  const constraints::FormulationSettings& fs)
      : IntervalFormulationConstraints<8>("h_band", sp, 2, fs), off_{off1, off2}, eps_(eps),
        jets_(static_cast<std::size_t>(sp->spans())) {}

 protected:
  void expand(Eigen::Ref<const Eigen::VectorXd> x) override { expandBothJoints(spline(), x, off_[0], off_[1], jets_); }
  void fill(int s, int side, std::array<double, kOrder + 1>& coef, LocalMatrix& dcoef) const override {
    const IntervalJets& J = jets_[static_cast<std::size_t>(s)];
    const Eigen::Matrix4d& M = spline().spanMatrix(s);
    const double sign = side == 0 ? -1.0 : 1.0;
    for (int j = 0; j <= kOrder; ++j) coef[static_cast<std::size_t>(j)] = sign * J.h[j];
    coef[0] += eps_;
    for (int a = 0; a < 8; ++a) {
      const JetK d = J.minus_sin[a / 4] * basisJet(M, a % 4);
      for (int j = 0; j <= kOrder; ++j) dcoef(j, a) = sign * d[j];
    }
  }
  void secondDerivative(int s, int side, int a, int b, JetK& d2) const override {
    // h is a sum of functions of one joint each: no cross-joint second derivative.
    if (a / 4 != b / 4) return;
    const Eigen::Matrix4d& M = spline().spanMatrix(s);
    d2 = (side == 0 ? -1.0 : 1.0) * (jets_[static_cast<std::size_t>(s)].minus_cos[a / 4] * basisJet(M, a % 4) *
                                     basisJet(M, b % 4));
  }
  Eigen::Index column(int s, int a) const override { return off_[a / 4] + s + a % 4; }

 private:
  Eigen::Index off_[2];
  double eps_;
  std::vector<IntervalJets> jets_;
};

/// pi/2 - q1 >= 0 (side 0) and q1 + pi/2 >= 0 (side 1) on every interval (Eliminated variant:
/// q2 = acos(1 - cos q1) exists and is smooth only there). q1 is cubic on an interval: its Taylor
/// polynomial is exact, and linear in the control points (no Hessian).
class Q1BoundConstraints final : public IntervalFormulationConstraints<4> {
 public:
  Q1BoundConstraints(std::shared_ptr<const UniformCubicSpline> sp, Eigen::Index off1,
                     const constraints::FormulationSettings& fs)
      : IntervalFormulationConstraints<4>("q1_bounds", sp, 2, fs), off_(off1),
        pieces_(static_cast<std::size_t>(sp->spans())) {}

 protected:
  void expand(Eigen::Ref<const Eigen::VectorXd> x) override {
    for (int s = 0; s < spline().spans(); ++s)
      pieces_[static_cast<std::size_t>(s)] = spline().spanMatrix(s) * x.segment<4>(off_ + s);
  }
  void fill(int s, int side, std::array<double, kOrder + 1>& coef, LocalMatrix& dcoef) const override {
    const Eigen::Matrix4d& M = spline().spanMatrix(s);
    const Eigen::Vector4d& c = pieces_[static_cast<std::size_t>(s)];
    const double sign = side == 0 ? -1.0 : 1.0;
    coef.fill(0.0);
    for (int j = 0; j < 4; ++j) coef[static_cast<std::size_t>(j)] = sign * c[j];
    coef[0] += kHalfPi;
    dcoef.setZero();
    dcoef.topRows<4>() = sign * M;
  }
  void secondDerivative(int, int, int, int, JetK&) const override {}
  Eigen::Index column(int s, int a) const override { return off_ + s + a; }

 private:
  Eigen::Index off_;
  std::vector<Eigen::Vector4d> pieces_;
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
  if (s.samples < 1) throw InputError("two-link arm: samples must be >= 1");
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

nlp::SolverSettings twoLinkSolverSettings() {
  nlp::SolverSettings s;
  s.max_iterations = 500;
  s.extra_options["mu_init"] = "1e-6";
  s.extra_options["slack_bound_push"] = "1e-8";
  s.extra_options["slack_bound_frac"] = "1e-8";
  return s;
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
  constraints::FormulationSettings fs;
  fs.kind = settings.formulation;
  fs.order = kOrder;
  fs.samples = settings.samples;
  switch (settings.variant) {
    case TwoLinkVariant::BothJointsTaylorEquality:
      problem.addConstraintSet(std::make_unique<TaylorEqualityConstraints>(spline, info.q1_offset, info.q2_offset));
      info.equalities = settings.intervals * (kOrder + 1);
      break;
    case TwoLinkVariant::BothJointsBand:
      problem.addConstraintSet(
          std::make_unique<BandConstraints>(spline, info.q1_offset, info.q2_offset, settings.band, fs));
      break;
    case TwoLinkVariant::Eliminated:
      problem.addConstraintSet(std::make_unique<Q1BoundConstraints>(spline, info.q1_offset, fs));
      break;
  }
  problem.addCostTerm(std::make_unique<EndHeightCost>(
      info.q1_offset + n - 1, eliminated ? -1 : info.q2_offset + n - 1, twoLinkTargetHeight(settings)));
  std::vector<Eigen::Index> joints{info.q1_offset};
  if (!eliminated) joints.push_back(info.q2_offset);
  if (settings.smoothing > 0.0) problem.addCostTerm(std::make_unique<SmoothnessCost>(joints, n, settings.smoothing));
  info.free_variables = eliminated ? n - 1 : 2 * (n - 1);
  problem.finalize();
  if (settings.variant != TwoLinkVariant::BothJointsTaylorEquality)
    info.inequalities = static_cast<int>(problem.numConstraints());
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
