#pragma once
/// \file
/// Setup of the force problem for a fixed motion (docs/forces.md): the Taylor expansion of the
/// motion (force_expansion.hpp: intervals, affine force models, cost; shared between problems on
/// the same motion) plus what the friction rows of THIS problem add: each point's friction
/// coefficient, the friction functions of the friction model and their slots (row order).
/// Everything evaluated inside the solvers' callbacks is then small dense linear algebra on these.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "contacto/contact/friction.hpp"
#include "contacto/forces/force_expansion.hpp"
#include "contacto/forces/force_optimization.hpp"
#include "contacto/forces/friction_slots.hpp"

namespace contacto {

/// Name of the force problem's variable set (the f~ control points) in the NLP layout: every
/// force component finds its columns through it (nlp::VariableLayout::offset).
inline constexpr char kForceVariables[] = "force_control_points";

/// The immutable setup of one force problem.
class ForceProblemSetup {
 public:
  /// Validates the input (InputError naming the field); expands the motion unless
  /// input.expansion serves the input (ForceExpansion::serves), then reuses it.
  explicit ForceProblemSetup(const ForceOptimizationInput& input);
  /// The same with a candidate expansion (null, or one that does not serve the input: computed).
  ForceProblemSetup(const ForceOptimizationInput& input, std::shared_ptr<const ForceExpansion> expansion);

  const ForceOptimizationInput& input() const { return input_; }
  /// The motion's expansion this problem uses (shareable with other problems on the same motion).
  const std::shared_ptr<const ForceExpansion>& expansion() const { return expansion_; }

  // The expansion's sizes, intervals and point data (force_expansion.hpp).
  const Model& model() const { return expansion_->model(); }
  const FixedRoot& root() const { return expansion_->root(); }
  const FedParametrization& fed() const { return expansion_->fed(); }
  int order() const { return expansion_->order(); }
  int forceDegree() const { return expansion_->forceDegree(); }
  int controlPoints() const { return expansion_->controlPoints(); }
  int reducedDimension() const { return expansion_->reducedDimension(); }  ///< D = 3k - 6
  /// Size of the force variable set: x[c D + d] is component d of control point c.
  Eigen::Index numVariables() const { return expansion_->numVariables(); }
  int pointCount() const { return expansion_->pointCount(); }
  const std::vector<IntervalTaylorModel>& intervals() const { return expansion_->intervals(); }
  std::vector<std::pair<double, double>> intervalBounds() const { return expansion_->intervalBounds(); }
  /// Reference force W = M g / k [N] used to scale rows and the cost.
  double referenceForce() const { return expansion_->referenceForce(); }
  /// Per point (parametrization order): surface index in the ContactSet, point index in it, link point.
  int surfaceOfPoint(int p) const { return expansion_->surfaceOfPoint(p); }
  int indexInSurface(int p) const { return expansion_->indexInSurface(p); }
  const LinkPoint& linkPoint(int p) const { return expansion_->linkPoint(p); }
  /// Surface axes (t1, t2, n: n the inward normal) of point p's surface in its link frame.
  const Eigen::Matrix3d& surfaceAxes(int p) const { return expansion_->surfaceAxes(p); }
  /// Link of the point's surface (model link index).
  std::size_t pointLink(int p) const { return expansion_->linkPoint(p).link; }
  /// Friction coefficient of point p (its surface's).
  double mu(int p) const { return mu_[static_cast<std::size_t>(p)]; }

  /// The functions constrained at each point, in row order.
  const std::vector<FrictionFunction>& functions() const { return slots_.functions(); }
  /// The (interval, point, function) slots of the friction rows, in row order.
  const FrictionSlots& slots() const { return slots_; }
  /// Scale of the rows of a function (average normal force W = M g / k, or W^2 for the cone).
  double functionScale(FrictionFunction fn) const;

  /// The force spline with control points from x (x[c D + d] = component d of control point c).
  BSpline forceSpline(const Eigen::VectorXd& x) const { return expansion_->forceSpline(x); }
  /// x from a force spline of the same degree, knots and dimension (InputError otherwise).
  Eigen::VectorXd variablesOf(const BSpline& force_spline) const { return expansion_->variablesOf(force_spline); }

  // The affine force models at the force variables x (size numVariables()). Allocation-free.

  /// Taylor coefficients (K+1) of function fn of point_model on interval iv.
  void functionCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model, FrictionFunction fn,
                            Eigen::Ref<const Eigen::VectorXd> x, double* c) const;
  /// The surface-frame coefficients the constraint functions see: localForceCoefficients with
  /// u_n shifted by -constraint_margin / mu (settings.constraint_margin).
  void constraintForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                   Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> u) const;
  /// Surface-frame (rows t1.f, t2.f, n.f) force coefficients (columns m) of point_model.
  void localForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                              Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> u) const {
    expansion_->localForceCoefficients(iv, point_model, x, u);
  }
  /// World-frame force coefficients of point_model.
  void worldForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                              Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> f) const {
    expansion_->worldForceCoefficients(iv, point_model, x, f);
  }

  /// The cost (force_expansion.hpp): per interval, the unscaled value at x, the whole quadratic,
  /// its unconstrained minimizer.
  const std::vector<IntervalCost>& intervalCosts() const { return expansion_->intervalCosts(); }
  double cost(const Eigen::VectorXd& x) const { return expansion_->cost(x); }
  void costQuadratic(Eigen::SparseMatrix<double>& lower, Eigen::VectorXd& b, double& c) const {
    expansion_->costQuadratic(lower, b, c);
  }
  Eigen::VectorXd unconstrainedMinimizer() const { return expansion_->unconstrainedMinimizer(); }

 private:
  ForceOptimizationInput input_;
  std::shared_ptr<const ForceExpansion> expansion_;
  std::vector<double> mu_;
  FrictionSlots slots_;
};

}  // namespace contacto
