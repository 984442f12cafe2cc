#pragma once
/// \file
/// The Taylor expansion of a force problem (docs/forces.md "Setup"), computed once per motion:
///   1. intervals: union of the motion's and the force spline's breakpoints, subdivided;
///   2. on each interval, the order-K Taylor coefficients of d_f and of the moving contact points
///      and frames, from forward kinematics and Newton-Euler run on Jet<K> (q enters with order
///      K + 2 through q, q', q'' of the motion's polynomial piece);
///   3. every point force as an AFFINE map of the interval's local f~ control points:
///        f_m = (Y d_f)_m + sum_{a+b=m} Z_a f~_b,   f~_b = sum_k M(b, k) P_{c0+k}      (eq. 11)
///      with Z_a the Taylor coefficients of Z(q(t)) and M the force spline's span matrix; the
///      same in the point's surface frame (t1.f, t2.f, n.f) for the friction functions;
///   4. the cost integral |f|^2 (+ regularization) as a quadratic of the local variables.
/// All of it depends on the robot, the root, the contact GEOMETRY (links, points, surface axes),
/// the motion and the discretization (force spline, intervals, K, regularization), and on nothing
/// else: not on the friction coefficients, the formulation, the friction model, the margin or the
/// solver. So one expansion serves every formulation of `study compare`, every step of `study
/// frontier` on mu and the dense check of a solution (ForceOptimizationInput::expansion,
/// ForceOptimizationResult::expansion); ForceProblemSetup adds what the friction rows need.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/forces/force_optimization.hpp"
#include "contacto/model/fixed_root.hpp"

namespace contacto {

/// One contact point on one interval: its force as affine Taylor series in the local variables.
struct PointTaylorModel {
  int point = 0;                       ///< parametrization index (root surface's points first)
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

/// Cost  integral |f|^2 + regularization integral |f~''|^2 on one interval, as the quadratic
/// x_loc^T A x_loc + 2 b^T x_loc + c of the interval's local variables (exact integral of the
/// order-K Taylor model: a polynomial of degree 2K).
struct IntervalCost {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  double c = 0.0;
};

class ForceExpansion {
 public:
  /// Validates the input (InputError naming the field) and expands the motion.
  explicit ForceExpansion(const ForceOptimizationInput& input);

  /// True when this expansion is the one `input` would compute: the same model object, root,
  /// contact geometry, motion and discretization settings (exact comparison; friction
  /// coefficients, formulation, friction model, margin and solver settings may differ).
  bool serves(const ForceOptimizationInput& input) const;

  const Model& model() const { return *model_; }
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
  /// Reference force W = M g / k [N] used to scale rows and the cost.
  double referenceForce() const { return reference_force_; }

  /// Per point (parametrization order): surface index in the ContactSet, point index in it, link point.
  int surfaceOfPoint(int p) const { return surface_of_point_[static_cast<std::size_t>(p)]; }
  int indexInSurface(int p) const { return index_in_surface_[static_cast<std::size_t>(p)]; }
  const LinkPoint& linkPoint(int p) const { return links_[static_cast<std::size_t>(p)]; }
  /// Surface axes (t1, t2, n: n the inward normal) of point p's surface in its link frame.
  const Eigen::Matrix3d& surfaceAxes(int p) const { return axes_[static_cast<std::size_t>(p)]; }

  /// The force spline with control points from x (x[c D + d] = component d of control point c).
  BSpline forceSpline(const Eigen::VectorXd& x) const;
  /// x from a force spline of the same degree, knots and dimension (InputError otherwise).
  Eigen::VectorXd variablesOf(const BSpline& force_spline) const;

  /// Surface-frame (rows t1.f, t2.f, n.f) force coefficients (columns m) of point_model at x. Allocation-free.
  void localForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                              Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> u) const;
  /// World-frame force coefficients of point_model at x. Allocation-free.
  void worldForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                              Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> f) const;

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

  // What the expansion was computed from (serves() compares against it).
  std::shared_ptr<const Model> model_;
  std::string root_link_;
  Eigen::Matrix4d root_pose_;
  ContactSet contacts_;  // its geometry; the friction coefficients are not used
  BSpline motion_;
  ForceProblemSettings settings_;  // its discretization fields only are used

  FixedRoot root_;
  FedParametrization fed_;
  BSpline force_;  // zero control points: knots / span matrices only
  int order_ = 5;
  int reduced_ = 0;
  double reference_force_ = 1.0;
  std::vector<LinkPoint> links_;
  std::vector<Eigen::Matrix3d> axes_;
  std::vector<int> surface_of_point_, index_in_surface_;
  std::vector<IntervalTaylorModel> intervals_;
  std::vector<IntervalCost> costs_;
};

}  // namespace contacto
