#pragma once
/// \file
/// Setup of the force problem, done once for a fixed motion (docs/forces.md):
///   1. intervals: union of the motion's and the force spline's breakpoints, subdivided;
///   2. on each interval, the order-K Taylor coefficients of d_f and of the moving contact points
///      and normals, from forward kinematics and Newton-Euler run on Jet<K> (q enters with
///      order K + 2 through q, q', q'' of the motion's polynomial piece);
///   3. every point force as an AFFINE map of the interval's local f~ control points:
///        f_m = (Y d_f)_m + sum_{a+b=m} Z_a f~_b,   f~_b = sum_k M(b, k) P_{c0+k}      (eq. 11)
///      with Z_a the Taylor coefficients of Z(q(t)) and M the force spline's span matrix; the
///      same in the point's surface frame (t1.f, t2.f, n.f) for the friction functions.
/// Everything evaluated inside IPOPT's callbacks is then small dense linear algebra on these.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/contact/friction.hpp"
#include "contacto/forces/force_optimization.hpp"
#include "contacto/forces/friction_slots.hpp"
#include "contacto/model/fixed_root.hpp"

namespace contacto {

/// Name of the force problem's variable set (the f~ control points) in the NLP layout: every
/// force component finds its columns through it (nlp::VariableLayout::offset).
inline constexpr char kForceVariables[] = "force_control_points";

/// One contact point on one interval: its force as affine Taylor series in the local variables.
struct PointTaylorModel {
  int point = 0;                       ///< parametrization index (root surface's points first)
  double mu = 0.0;
  std::vector<Eigen::Index> columns;   ///< local variable indices the force depends on
  /// World frame: coefficient m of component a of f = world_offset(a, m) + world_linear[a].row(m) * x(columns).
  Eigen::MatrixXd world_offset;                 ///< 3 x (K+1)
  std::array<Eigen::MatrixXd, 3> world_linear;  ///< (K+1) x columns.size() each
  /// Surface frame (t1.f, t2.f, n.f), same layout.
  Eigen::MatrixXd local_offset;
  std::array<Eigen::MatrixXd, 3> local_linear;
};

/// One constraint interval [t_a, t_b], tau = t - t_mid in [-h, h].
struct IntervalTaylorModel {
  double t_a = 0, t_b = 0, t_mid = 0, h = 0;
  int motion_span = 0, force_span = 0, first_control_point = 0;
  Eigen::Index first_variable = 0;   ///< index of the first local variable in the force variables
  Eigen::Index local_variables = 0;  ///< (p + 1) (3k - 6)
  Eigen::MatrixXd force_span_matrix; ///< (p+1) x (p+1): coefficient b of f~ = sum_k M(b, k) P_{c0+k}
  Eigen::MatrixXd wrench;            ///< 6 x (K+1): Taylor coefficients of d_f
  std::vector<PointTaylorModel> points;  ///< parametrization order
};

/// The immutable setup of one force problem.
class ForceProblemSetup {
 public:
  /// Validates the input (InputError naming the field) and precomputes everything.
  explicit ForceProblemSetup(const ForceOptimizationInput& input);

  const ForceOptimizationInput& input() const { return input_; }
  const Model& model() const { return *input_.model; }
  const FixedRoot& root() const { return root_; }
  const FedParametrization& fed() const { return fed_; }
  int order() const { return order_; }
  int forceDegree() const { return force_.degree(); }
  int controlPoints() const { return force_.numControlPoints(); }
  int reducedDimension() const { return reduced_; }  ///< D = 3k - 6
  /// Size of the force variable set: x[c D + d] is component d of control point c.
  Eigen::Index numVariables() const { return static_cast<Eigen::Index>(reduced_) * controlPoints(); }
  int pointCount() const { return static_cast<int>(links_.size()); }
  const std::vector<IntervalTaylorModel>& intervals() const { return intervals_; }
  std::vector<std::pair<double, double>> intervalBounds() const;

  /// The functions constrained at each point, in row order.
  const std::vector<FrictionFunction>& functions() const { return slots_.functions(); }
  /// The (interval, point, function) slots of the friction rows, in row order.
  const FrictionSlots& slots() const { return slots_; }
  /// Scale of the rows of a function (average normal force W = M g / k, or W^2 for the cone).
  double functionScale(FrictionFunction fn) const;
  /// Reference force W = M g / k [N] used to scale rows and the cost.
  double referenceForce() const { return reference_force_; }

  /// Per point (parametrization order): surface index in the ContactSet, point index in it, link point.
  int surfaceOfPoint(int p) const { return surface_of_point_[static_cast<std::size_t>(p)]; }
  int indexInSurface(int p) const { return index_in_surface_[static_cast<std::size_t>(p)]; }
  const LinkPoint& linkPoint(int p) const { return links_[static_cast<std::size_t>(p)]; }
  /// Inward normal / surface axes (t1, t2, n) of point p's surface in its link frame.
  const Eigen::Matrix3d& surfaceAxes(int p) const { return axes_[static_cast<std::size_t>(p)]; }
  /// Link of the point's surface (model link index).
  std::size_t pointLink(int p) const { return links_[static_cast<std::size_t>(p)].link; }

  /// The force spline with control points from x (x[c D + d] = component d of control point c).
  BSpline forceSpline(const Eigen::VectorXd& x) const;
  /// x from a force spline of the same degree, knots and dimension (InputError otherwise).
  Eigen::VectorXd variablesOf(const BSpline& force_spline) const;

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
                              Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> u) const;
  /// World-frame force coefficients of point_model.
  void worldForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                              Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> f) const;

  /// Cost  integral |f|^2 + regularization integral |f~''|^2 on each interval, as the quadratic
  /// x_loc^T A x_loc + 2 b^T x_loc + c of the interval's local variables (exact integral of the
  /// order-K Taylor model: a polynomial of degree 2K).
  struct IntervalCost {
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    double c = 0.0;
  };
  const std::vector<IntervalCost>& intervalCosts() const { return costs_; }
  /// The unscaled cost at x.
  double cost(const Eigen::VectorXd& x) const;
  /// The whole cost as x^T A x + 2 b^T x + c (`lower`: A's lower triangle, banded: every
  /// interval's block covers a contiguous range of variables).
  void costQuadratic(Eigen::SparseMatrix<double>& lower, Eigen::VectorXd& b, double& c) const;
  /// The unconstrained minimizer of the cost (the initial guess of the solver): the best
  /// Newton-Euler-consistent forces in the least-squares sense, ignoring friction.
  Eigen::VectorXd unconstrainedMinimizer() const;

 private:
  template <int K>
  void expand();
  void expandOrder();
  void buildIntervals();
  void buildCosts();
  std::vector<Eigen::Index> pointColumns(int point) const;

  ForceOptimizationInput input_;
  FixedRoot root_;
  FedParametrization fed_;
  BSpline force_;  // zero control points: knots / span matrices only
  int order_ = 5;
  int reduced_ = 0;
  double reference_force_ = 1.0;
  std::vector<LinkPoint> links_;
  std::vector<Eigen::Matrix3d> axes_;
  std::vector<int> surface_of_point_, index_in_surface_;
  std::vector<double> mu_;
  FrictionSlots slots_;
  std::vector<IntervalTaylorModel> intervals_;
  std::vector<IntervalCost> costs_;
};

}  // namespace contacto
