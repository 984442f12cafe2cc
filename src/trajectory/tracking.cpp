#include "contacto/trajectory/tracking.hpp"

#include <cmath>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/motion/whole_body_ik.hpp"
#include "contacto/nlp/problem.hpp"
#include "contacto/trajectory/free_duration.hpp"
#include "contacto/trajectory/goals.hpp"
#include "contacto/trajectory/spline_costs.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"

namespace contacto {

namespace {

std::string goalName(std::size_t i) { return "goals.poses[" + std::to_string(i) + "]"; }

bool gaussNewtonHessian(const TrajectoryEvaluation& e) {
  return e.setup().settings.hessian == TrajectoryHessian::GaussNewton;
}

/// Global column of joint c of control point cp, -1 for the fixed front (P_0..P_2 = q0).
Eigen::Index jointColumn(const TrajectoryEvaluation& e, int cp, int c) {
  if (cp < TrajectorySetup::kFixedFront) return -1;
  return e.qOffset() + static_cast<Eigen::Index>(cp - TrajectorySetup::kFixedFront) * e.setup().nq + c;
}

/// w_ref int_0^T |q - q_ref|^2 dt = w_ref T tr(P G_0 P^T - 2 P C R^T + R G_r R^T), exact.
class ReferenceCost final : public nlp::CostTerm {
 public:
  explicit ReferenceCost(TrajectoryEvaluation& e)
      : nlp::CostTerm("reference"), e_(e),
        cost_(SplineQuadraticCost::reference(e.jointSpline(), trackingReference(e.setup()),
                                             Eigen::VectorXd::Ones(e.setup().nq))),
        d_p_(e.setup().nq, e.setup().joint_control_points) {}
  void linkWithVariables(const nlp::VariableLayout& vars) override { e_.link(vars); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { e_.update(x); }
  double weight() const { return e_.setup().settings.tracking.weight_reference; }
  double value() const override {
    return weight() * cost_.value(e_.jointSpline().controlPoints(), e_.duration());
  }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> grad) const override {
    const TrajectorySetup& s = e_.setup();
    grad.setZero();
    double dT = 0.0;
    cost_.gradient(e_.jointSpline().controlPoints(), e_.duration(), d_p_, dT);
    for (int cp = TrajectorySetup::kFixedFront; cp < s.joint_control_points; ++cp)
      grad.segment(jointColumn(e_, cp, 0), s.nq) = weight() * d_p_.col(cp);
    if (e_.tColumn() >= 0) grad[e_.tColumn()] = weight() * dT;  // the reference in normalized time: c = T (...)
  }
  /// Exact and constant: d^2 / dP_{i,c} dP_{j,c} = 2 w T G_0(i, j).
  bool hasHessian() const override { return gaussNewtonHessian(e_); }
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    forEachEntry([&](Eigen::Index r, Eigen::Index c, double) { pattern.add(r, c); });
    if (e_.tColumn() >= 0)
      forEachDurationEntry(e_, cost_, 0.0, d_p_, [&](Eigen::Index r, Eigen::Index c, double) { pattern.add(r, c); });
  }
  void hessianValues(double objective_factor, Eigen::Ref<Eigen::VectorXd> values) const override {
    Eigen::Index n = 0;
    forEachEntry([&](Eigen::Index, Eigen::Index, double v) { values[n++] = objective_factor * v; });
    if (e_.tColumn() >= 0)  // Gauss–Newton in T (free_duration.hpp)
      forEachDurationEntry(e_, cost_, objective_factor * weight(), d_p_,
                           [&](Eigen::Index, Eigen::Index, double v) { values[n++] = v; });
  }

 private:
  template <class Visit>
  void forEachEntry(Visit&& visit) const {
    const TrajectorySetup& s = e_.setup();
    const double factor = 2.0 * weight() * std::pow(e_.duration(), cost_.exponent());
    for (int i = TrajectorySetup::kFixedFront; i < s.joint_control_points; ++i)
      for (int j = TrajectorySetup::kFixedFront; j <= i; ++j) {
        const double g = cost_.gram()(i, j);
        if (g == 0.0) continue;
        for (int c = 0; c < s.nq; ++c) visit(jointColumn(e_, i, c), jointColumn(e_, j, c), factor * g);
      }
  }

  TrajectoryEvaluation& e_;
  SplineQuadraticCost cost_;
  mutable Eigen::MatrixXd d_p_;  // scratch
};

/// The pose goals' rows: per goal 3 position rows (and 3 orientation rows), bounds +- tolerance.
class PoseGoalRows final : public nlp::ConstraintSet {
 public:
  explicit PoseGoalRows(TrajectoryEvaluation& e)
      : nlp::ConstraintSet("pose_goals", bounds(e.setup(), -1.0), bounds(e.setup(), 1.0)),
        e_(e), data_(e.setup().model), q_(e.setup().nq), basis_(e.setup().settings.joint_degree + 1),
        frame_(6, e.setup().nq), rows_(6, e.setup().nq) {
    const auto& goals = e.setup().settings.tracking.poses;
    for (const PoseGoal& g : goals) {
      Goal info;
      info.link = e.setup().model.linkIndex(g.link);
      info.rows = g.orientation ? 6 : 3;
      info.row0 = row_count_;
      int first = 0;
      e.jointSpline().basisFunctions(g.s, 0, first, basis_);
      info.first = first;
      row_count_ += info.rows;
      goals_.push_back(info);
    }
    value_.resize(row_count_);
    jacobian_.resize(row_count_, (e.setup().settings.joint_degree + 1) * e.setup().nq);
  }
  static Eigen::VectorXd bounds(const TrajectorySetup& s, double sign) {
    std::vector<double> b;
    for (const PoseGoal& g : s.settings.tracking.poses) {
      for (int a = 0; a < 3; ++a) b.push_back(sign * g.position_tolerance);
      if (g.orientation)
        for (int a = 0; a < 3; ++a) b.push_back(sign * g.orientation_tolerance);
    }
    return Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
  }
  void linkWithVariables(const nlp::VariableLayout& vars) override { e_.link(vars); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    e_.update(x);
    const TrajectorySetup& s = e_.setup();
    const int nq = s.nq, p = s.settings.joint_degree;
    for (std::size_t i = 0; i < goals_.size(); ++i) {
      const PoseGoal& g = s.settings.tracking.poses[i];
      const Goal& info = goals_[i];
      e_.jointSpline().evaluate(g.s, 0, q_);
      forwardKinematics(s.model, s.root, data_, q_);
      const Pose<double> pose = framePose(s.model, data_, info.link);
      value_.segment<3>(info.row0) = pose.translation + pose.rotation * g.point - g.position;
      frameJacobian(s.model, s.root, data_, info.link, g.point, frame_);  // [point velocity; angular]
      rows_.topRows<3>() = frame_.topRows<3>();
      if (g.orientation) {
        const Eigen::Vector3d phi = rotationLog(pose.rotation * g.orientation->toRotationMatrix().transpose());
        value_.segment<3>(info.row0 + 3) = phi;
        rows_.bottomRows<3>().noalias() = inverseLeftJacobianSO3(phi) * frame_.bottomRows<3>();
      }
      int first = 0;
      e_.jointSpline().basisFunctions(g.s, 0, first, basis_);
      for (int k = 0; k <= p; ++k)
        jacobian_.block(info.row0, static_cast<Eigen::Index>(k) * nq, info.rows, nq) = basis_[k] * rows_.topRows(info.rows);
    }
  }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = value_; }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    forEachEntry([&](Eigen::Index r, Eigen::Index c, Eigen::Index, Eigen::Index) { pattern.add(r, c); });
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index n = 0;
    forEachEntry([&](Eigen::Index, Eigen::Index, Eigen::Index r, Eigen::Index lc) { v[n++] = jacobian_(r, lc); });
  }
  /// Curvature neglected (Gauss–Newton), as for every other constraint of the problem.
  bool hasHessian() const override { return gaussNewtonHessian(e_); }

 private:
  struct Goal {
    std::size_t link = 0;
    int rows = 3, first = 0;
    Eigen::Index row0 = 0;
  };
  /// Every nonzero: global row and column, row and local column of jacobian_.
  template <class Visit>
  void forEachEntry(Visit&& visit) const {
    const int nq = e_.setup().nq, p = e_.setup().settings.joint_degree;
    for (const Goal& info : goals_)
      for (int r = 0; r < info.rows; ++r)
        for (int k = 0; k <= p; ++k)
          for (int c = 0; c < nq; ++c) {
            const Eigen::Index col = jointColumn(e_, info.first + k, c);
            if (col >= 0) visit(info.row0 + r, col, info.row0 + r, static_cast<Eigen::Index>(k) * nq + c);
          }
  }

  TrajectoryEvaluation& e_;
  Data<double> data_;
  Eigen::VectorXd q_, basis_;
  Eigen::MatrixXd frame_, rows_;
  std::vector<Goal> goals_;
  Eigen::Index row_count_ = 0;
  Eigen::VectorXd value_;
  Eigen::MatrixXd jacobian_;
};

}  // namespace

void validateTracking(const TrajectorySetup& setup) {
  const TrackingSettings& t = setup.settings.tracking;
  const Model& model = setup.model;
  if (!(t.weight_reference >= 0.0) || !std::isfinite(t.weight_reference))
    throw InputError("weights.reference: expected a finite number >= 0");
  if (t.reference) {
    if (t.reference->dimension() != setup.nq)
      throw InputError("reference: a motion of dimension " + std::to_string(t.reference->dimension()) + ", expected nq = " +
                       std::to_string(setup.nq));
    if (std::abs(t.reference->t0()) > 1e-12 || std::abs(t.reference->t1() - 1.0) > 1e-12)
      throw InputError("reference: expected a motion in normalized time on [0, 1]");
  }
  for (std::size_t i = 0; i < t.poses.size(); ++i) {
    const PoseGoal& g = t.poses[i];
    if (!model.hasLink(g.link))
      throw InputError(goalName(i) + ".link: no link '" + g.link + "' in " + model.sourceName());
    if (!(g.s >= 0.0 && g.s <= 1.0)) throw InputError(goalName(i) + ".time: outside the motion");
    if (!g.point.allFinite() || !g.position.allFinite())
      throw InputError(goalName(i) + ": expected finite point and position");
    if (!(g.position_tolerance > 0.0) || !(g.orientation_tolerance > 0.0))
      throw InputError(goalName(i) + ": expected tolerances > 0");
  }
}

BSpline trackingReference(const TrajectorySetup& setup) {
  if (setup.settings.tracking.reference) return *setup.settings.tracking.reference;
  Eigen::MatrixXd P(setup.nq, 2);
  P.col(0) = P.col(1) = setup.q0;
  return BSpline(1, {0.0, 0.0, 1.0, 1.0}, P);
}

void addTrackingComponents(nlp::Problem& problem, TrajectoryEvaluation& evaluation) {
  const TrackingSettings& t = evaluation.setup().settings.tracking;
  if (t.weight_reference > 0.0) problem.addCostTerm(std::make_unique<ReferenceCost>(evaluation));
  if (!t.poses.empty()) problem.addConstraintSet(std::make_unique<PoseGoalRows>(evaluation));
}

PoseGoalError poseGoalErrorAt(const Model& model, const FixedRoot& root, const BSpline& q, const PoseGoal& goal) {
  Data<double> d(model);
  forwardKinematics(model, root, d, q.evaluate(goal.s));
  const Pose<double> pose = framePose(model, d, model.linkIndex(goal.link));
  PoseGoalError e;
  e.position = (pose.translation + pose.rotation * goal.point - goal.position).cwiseAbs().maxCoeff();
  if (goal.orientation)
    e.orientation = rotationLog(pose.rotation * goal.orientation->toRotationMatrix().transpose()).cwiseAbs().maxCoeff();
  return e;
}

Eigen::VectorXd poseGoalError(const TrajectoryEvaluation& evaluation, const PoseGoal& goal) {
  const TrajectorySetup& s = evaluation.setup();
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = goal.position;
  if (goal.orientation) target.linear() = goal.orientation->toRotationMatrix();
  const GoalValue v = framePoseGoal(s.model, s.root, evaluation.jointSpline(), s.model.linkIndex(goal.link), goal.point,
                                    goal.s, target);
  return goal.orientation ? v.value : Eigen::VectorXd(v.value.head<3>());
}

}  // namespace contacto
