// The Sec. II two-link example (see two_link_arm.hpp): three ways of holding
// cos q1 + cos q2 = 1 over time intervals, solved with IPOPT through the nlp layer. The joints are
// B-splines of the spline layer; the interval constraints are sip::IntervalConstraintSet /
// sip::TaylorCoefficientEqualities over the Taylor models below, every component finding its
// variable sets ("q1", "q2") through the layout.
#include "contacto/study/two_link_arm.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "contacto/constraints/formulation.hpp"
#include "contacto/core/error.hpp"
#include "contacto/nlp/problem.hpp"
#include "contacto/nlp/solve.hpp"
#include "contacto/sip/interval_constraints.hpp"
#include "contacto/spline/bspline.hpp"
#include "contacto/taylor/jet.hpp"

namespace contacto::study {

namespace {

constexpr int kOrder = 5;   // K: Taylor order on each interval (the paper's 5)
constexpr int kDegree = 3;  // cubic B-splines
constexpr int kLocal = kDegree + 1;  // control points acting on one span
using JetK = Jet<kOrder>;
constexpr double kHalfPi = std::numbers::pi / 2.0;

// ---- the joint splines: clamped uniform cubic B-splines on [0, T], one span per interval ----

/// The knots and span matrices shared by both joints: span s is the s-th interval, control
/// points s..s+3 act on it, and q(t_mid + tau) = sum_j tau^j (M_s P_{s..s+3})_j.
class JointSplines {
 public:
  JointSplines(int spans, double duration)
      : spans_(spans),
        duration_(duration),
        basis_(kDegree, BSpline::clampedUniformKnots(kDegree, spans + kDegree, 0.0, duration),
               Eigen::MatrixXd::Zero(1, spans + kDegree)) {
    for (int s = 0; s < spans; ++s) {
      const double t_a = duration * s / spans, t_b = duration * (s + 1) / spans;
      const int span = basis_.spanOfInterval(t_a, t_b);
      if (basis_.firstControlPoint(span) != s)
        throw LogicError("two-link arm: span " + std::to_string(s) + " starts at control point " +
                         std::to_string(basis_.firstControlPoint(span)));
      matrices_.push_back(basis_.spanPolynomialMatrix(span, midpoint(s)));
    }
  }

  int spans() const { return spans_; }
  int controlPoints() const { return spans_ + kDegree; }
  double halfWidth() const { return 0.5 * duration_ / spans_; }
  double midpoint(int s) const { return duration_ * (s + 0.5) / spans_; }
  /// M(j, k): tau^j coefficient of basis function s + k on span s.
  const Eigen::MatrixXd& spanMatrix(int s) const { return matrices_[static_cast<std::size_t>(s)]; }
  /// The spline with control points P (one joint).
  BSpline spline(const Eigen::VectorXd& P) const { return BSpline(kDegree, basis_.knots(), P.transpose()); }

 private:
  int spans_;
  double duration_;
  BSpline basis_;  // zero control points: knots and span matrices only
  std::vector<Eigen::MatrixXd> matrices_;
};

/// Jet of the cubic piece sum_j c_j tau^j (orders above 3 are zero).
JetK pieceJet(const Eigen::Ref<const Eigen::VectorXd>& c) {
  JetK q;
  for (int j = 0; j < kLocal; ++j) q[j] = c[j];
  return q;
}

/// Jet of basis function k of a span (column k of its matrix).
JetK basisJet(const Eigen::MatrixXd& M, int k) { return pieceJet(M.col(k)); }

double q2FromQ1(double q1) { return std::acos(1.0 - std::cos(q1)); }

// ---- Taylor models ---------------------------------------------------------------------------

/// h = cos q1 + cos q2 - 1 on every span, with d cos q / dq = -sin q and d^2 = -cos q: the slots
/// are the spans (Equality: coef = h~) or (span, side) pairs (Band: side 0 eps - h~, side 1
/// eps + h~). Local columns of span s: q1's control points s..s+3, then q2's.
class ArmConstraintModels final : public sip::IntervalModels {
 public:
  enum class Kind { Equality, Band };
  ArmConstraintModels(std::shared_ptr<const JointSplines> splines, Kind kind, double eps)
      : splines_(std::move(splines)), kind_(kind), eps_(eps), jets_(static_cast<std::size_t>(splines_->spans())) {}

  int order() const override { return kOrder; }
  std::size_t slotCount() const override { return static_cast<std::size_t>(splines_->spans() * sides()); }
  double halfWidth(std::size_t) const override { return splines_->halfWidth(); }
  void linkWithVariables(const nlp::VariableLayout& vars) override {
    const Eigen::Index q1 = vars.offset("q1"), q2 = vars.offset("q2");
    offsets_ = {q1, q2};
    columns_.assign(slotCount(), {});
    for (std::size_t slot = 0; slot < slotCount(); ++slot) {
      const int s = span(slot);
      for (const Eigen::Index offset : offsets_)
        for (int k = 0; k < kLocal; ++k) columns_[slot].push_back(offset + s + k);
    }
  }
  std::span<const Eigen::Index> columns(std::size_t slot) const override { return columns_[slot]; }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    for (int s = 0; s < splines_->spans(); ++s) {
      const Eigen::MatrixXd& M = splines_->spanMatrix(s);
      SpanJets& J = jets_[static_cast<std::size_t>(s)];
      J.h = JetK(-1.0);
      for (int joint = 0; joint < 2; ++joint) {
        const JetK q = pieceJet(M * x.segment<kLocal>(offsets_[static_cast<std::size_t>(joint)] + s));
        JetK sq, cq;
        sincos(q, sq, cq);
        J.h += cq;
        J.minus_sin[static_cast<std::size_t>(joint)] = -sq;
        J.minus_cos[static_cast<std::size_t>(joint)] = -cq;
      }
    }
  }
  void coefficients(std::size_t slot, std::span<double> coef, Eigen::Ref<Eigen::MatrixXd> dcoef) const override {
    const int s = span(slot);
    const SpanJets& J = jets_[static_cast<std::size_t>(s)];
    const Eigen::MatrixXd& M = splines_->spanMatrix(s);
    const double sign = this->sign(slot);
    for (int j = 0; j <= kOrder; ++j) coef[static_cast<std::size_t>(j)] = sign * J.h[j];
    if (kind_ == Kind::Band) coef[0] += eps_;
    for (int a = 0; a < 2 * kLocal; ++a) {
      const JetK d = J.minus_sin[static_cast<std::size_t>(a / kLocal)] * basisJet(M, a % kLocal);
      for (int j = 0; j <= kOrder; ++j) dcoef(j, a) = sign * d[j];
    }
  }
  // h is a sum of functions of one joint each: no cross-joint second derivative.
  bool coupled(std::size_t, int a, int b) const override { return a / kLocal == b / kLocal; }
  void addCoefficientHessian(std::size_t slot, std::span<const double> weights,
                             Eigen::Ref<Eigen::MatrixXd> hessian) const override {
    const int s = span(slot);
    const SpanJets& J = jets_[static_cast<std::size_t>(s)];
    const Eigen::MatrixXd& M = splines_->spanMatrix(s);
    const double sign = this->sign(slot);
    for (int a = 0; a < 2 * kLocal; ++a)
      for (int b = (a / kLocal) * kLocal; b <= a; ++b) {
        const JetK d2 = J.minus_cos[static_cast<std::size_t>(a / kLocal)] * basisJet(M, a % kLocal) * basisJet(M, b % kLocal);
        double sum = 0.0;
        for (int j = 0; j <= kOrder; ++j) sum += weights[static_cast<std::size_t>(j)] * d2[j];
        hessian(a, b) += sign * sum;
      }
  }

 private:
  struct SpanJets {
    JetK h;
    std::array<JetK, 2> minus_sin, minus_cos;  // per joint
  };
  int sides() const { return kind_ == Kind::Band ? 2 : 1; }
  int span(std::size_t slot) const { return static_cast<int>(slot) / sides(); }
  double sign(std::size_t slot) const { return kind_ == Kind::Band && slot % 2 == 0 ? -1.0 : 1.0; }

  std::shared_ptr<const JointSplines> splines_;
  Kind kind_;
  double eps_;
  std::array<Eigen::Index, 2> offsets_{};
  std::vector<std::vector<Eigen::Index>> columns_;
  std::vector<SpanJets> jets_;
};

/// pi/2 - q1 >= 0 (side 0) and q1 + pi/2 >= 0 (side 1) on every span (Eliminated variant:
/// q2 = acos(1 - cos q1) exists and is smooth only there). q1 is cubic on a span: its Taylor
/// polynomial is exact, and linear in the control points (no Hessian).
class Q1BoundModels final : public sip::IntervalModels {
 public:
  explicit Q1BoundModels(std::shared_ptr<const JointSplines> splines)
      : splines_(std::move(splines)), pieces_(static_cast<std::size_t>(splines_->spans())) {}

  int order() const override { return kOrder; }
  std::size_t slotCount() const override { return static_cast<std::size_t>(2 * splines_->spans()); }
  double halfWidth(std::size_t) const override { return splines_->halfWidth(); }
  void linkWithVariables(const nlp::VariableLayout& vars) override {
    offset_ = vars.offset("q1");
    columns_.assign(slotCount(), {});
    for (std::size_t slot = 0; slot < slotCount(); ++slot)
      for (int k = 0; k < kLocal; ++k) columns_[slot].push_back(offset_ + static_cast<int>(slot / 2) + k);
  }
  std::span<const Eigen::Index> columns(std::size_t slot) const override { return columns_[slot]; }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    for (int s = 0; s < splines_->spans(); ++s)
      pieces_[static_cast<std::size_t>(s)] = splines_->spanMatrix(s) * x.segment<kLocal>(offset_ + s);
  }
  void coefficients(std::size_t slot, std::span<double> coef, Eigen::Ref<Eigen::MatrixXd> dcoef) const override {
    const int s = static_cast<int>(slot / 2);
    const Eigen::Vector4d& c = pieces_[static_cast<std::size_t>(s)];
    const double sign = slot % 2 == 0 ? -1.0 : 1.0;
    std::fill(coef.begin(), coef.end(), 0.0);
    for (int j = 0; j < kLocal; ++j) coef[static_cast<std::size_t>(j)] = sign * c[j];
    coef[0] += kHalfPi;
    dcoef.setZero();
    dcoef.topRows<kLocal>() = sign * splines_->spanMatrix(s);
  }
  bool linear() const override { return true; }

 private:
  std::shared_ptr<const JointSplines> splines_;
  Eigen::Index offset_ = 0;
  std::vector<std::vector<Eigen::Index>> columns_;
  std::vector<Eigen::Vector4d> pieces_;
};

// ---- cost ---------------------------------------------------------------------------------

/// End-effector height at the end of the motion, y(T) = sin q1(T) + sin q2(T), as a Jet<2> of
/// the end control point(s): exact value, first and second derivatives.
Jet<2> heightOfQ1Eliminated(const Jet<2>& q1) { return sin(q1) + sin(acos(1.0 - cos(q1))); }

/// (y(T) - target)^2 with y(T) from the last control points (clamped splines end on them).
class EndHeightCost final : public nlp::CostTerm {
 public:
  EndHeightCost(bool with_q2, double target) : nlp::CostTerm("end_height"), with_q2_(with_q2), target_(target) {}

  void linkWithVariables(const nlp::VariableLayout& vars) override {
    last1_ = vars.offset("q1") + vars.block("q1").size - 1;
    last2_ = with_q2_ ? vars.offset("q2") + vars.block("q2").size - 1 : -1;
  }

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
  bool with_q2_;
  Eigen::Index last1_ = 0, last2_ = -1;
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
  SmoothnessCost(std::vector<std::string> joints, int n, double weight)
      : nlp::CostTerm("smoothness"), joints_(std::move(joints)), n_(n), weight_(weight) {}

  void linkWithVariables(const nlp::VariableLayout& vars) override {
    offsets_.clear();
    for (const std::string& joint : joints_) offsets_.push_back(vars.offset(joint));
  }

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

  std::vector<std::string> joints_;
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
  s.mu_init = 1e-6;
  s.slack_bound_push = 1e-8;
  s.slack_bound_frac = 1e-8;
  return s;
}

double twoLinkTargetHeight(const TwoLinkSettings& s) {
  return std::sin(s.q1_start) + std::sin(q2FromQ1(s.q1_start)) + s.rise;
}

TwoLinkProblemInfo buildTwoLinkProblem(const TwoLinkSettings& settings, nlp::Problem& problem) {
  validate(settings);
  auto splines = std::make_shared<const JointSplines>(settings.intervals, settings.duration);
  const int n = splines->controlPoints();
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
  constraints::FormulationSettings formulation;
  formulation.formulation = settings.formulation;
  formulation.order = kOrder;
  formulation.samples = settings.samples;
  using Kind = ArmConstraintModels::Kind;
  switch (settings.variant) {
    case TwoLinkVariant::BothJointsTaylorEquality:
      problem.addConstraintSet(std::make_unique<sip::TaylorCoefficientEqualities>(
          "h_taylor_coefficients", std::make_unique<ArmConstraintModels>(splines, Kind::Equality, 0.0)));
      info.equalities = settings.intervals * (kOrder + 1);
      break;
    case TwoLinkVariant::BothJointsBand:
      problem.addConstraintSet(std::make_unique<sip::IntervalConstraintSet>(
          "h_band", std::make_unique<ArmConstraintModels>(splines, Kind::Band, settings.band), formulation,
          settings.critical_point_hessian));
      break;
    case TwoLinkVariant::Eliminated:
      problem.addConstraintSet(std::make_unique<sip::IntervalConstraintSet>(
          "q1_bounds", std::make_unique<Q1BoundModels>(splines), formulation, settings.critical_point_hessian));
      break;
  }
  problem.addCostTerm(std::make_unique<EndHeightCost>(!eliminated, twoLinkTargetHeight(settings)));
  std::vector<std::string> joints{"q1"};
  if (!eliminated) joints.push_back("q2");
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
  const JointSplines splines(settings.intervals, settings.duration);
  const int n = info.control_points;
  const bool eliminated = settings.variant == TwoLinkVariant::Eliminated;
  const double q1_0 = settings.q1_start, q2_0 = q2FromQ1(q1_0);
  const double target = twoLinkTargetHeight(settings);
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
  result.q1_control = x.segment(info.q1_offset, n);
  if (!eliminated) result.q2_control = x.segment(info.q2_offset, n);

  // Dense check with exact trigonometry and the B-splines themselves (not the Taylor models the
  // constraints used).
  const BSpline q1_spline = splines.spline(result.q1_control);
  const BSpline q2_spline = splines.spline(eliminated ? result.q1_control : result.q2_control);
  result.y_target = target;
  result.y_start = std::sin(q1_0) + std::sin(q2_0);
  result.max_abs_h = 0.0;
  result.min_q1_margin = INFINITY;
  Eigen::VectorXd value(1);
  for (int i = 0; i < settings.dense_samples; ++i) {
    const double t = settings.duration * i / (settings.dense_samples - 1);
    q1_spline.evaluate(t, 0, value);
    const double q1 = value[0];
    q2_spline.evaluate(t, 0, value);
    const double q2 = eliminated ? q2FromQ1(q1) : value[0];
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
