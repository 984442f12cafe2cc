#pragma once
/// \file
/// The friction constraints of every contact point on every interval as one nlp::ConstraintSet.
/// Per point the functions are (force in the point's surface frame u = (t1.f, t2.f, n.f), affine
/// in x through the setup's Taylor models; contact/friction.hpp defines them):
///   exact cone: g_n = u_n >= 0  and  g_c = mu^2 u_n^2 - u_1^2 - u_2^2 >= 0   (quadratic in x)
///   pyramid:    mu' u_n +- u_1 >= 0, mu' u_n +- u_2 >= 0 with mu' = mu / sqrt 2 (inscribed)
/// Rows come in slots (friction_slots.hpp: interval, point, function). A slot's rows are
///  - direct rows: the settings' formulation (constraints layer) on the function's Taylor
///    coefficients g_m: row = sum_m W_m g_m / scale, Jacobian = sum_m G_m dg_m/dx / scale (eq. 17),
///    Hessian of the Lagrangian sum_rows lambda d^2 row/dx^2 with
///      d^2 row/dx^2 = sum_m W_m d^2 g_m/dx^2  -  v v^T / g~''(tau)      v = d g~'(tau)/dx
///    (first term: 2 sum_a c_a L_a^T H(W) L_a, H(W)_ij = W_{i+j}, c = frictionWeights(Cone); the
///    second, the critical-point term of constraints/formulation.hpp, only for rows at a moving
///    interior critical point and only with settings.envelope_hessian);
///  - exchange rows (one per cut of a sip::CutSet): the function at the cut's fixed tau, or, for a
///    cut with a direction theta on a cone slot, the tangent plane
///    mu u_n - cos(theta) u_1 - sin(theta) u_2 >= 0 there (linear in x).
/// scale is W = M |g| / k (W^2 for the cone). With a constraint margin delta
/// (settings.constraint_margin) every function sees u_n - delta / mu instead of u_n
/// (ForceProblemSetup::constraintForceCoefficients): a constant shift, so the Jacobian and Hessian
/// formulas are unchanged. The columns are those of the variable set kForceVariables, wherever the
/// layout puts it.
#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "contacto/constraints/formulation.hpp"
#include "contacto/forces/force_setup.hpp"
#include "contacto/nlp/constraint_set.hpp"
#include "contacto/sip/cut_set.hpp"

namespace contacto {

class FrictionConstraints : public nlp::ConstraintSet {
 public:
  /// Direct rows: the setup's formulation on every slot. `setup` must outlive this object.
  explicit FrictionConstraints(const ForceProblemSetup& setup);
  /// Exchange rows: one per cut of family `family` of `cuts`, whose slots are setup.slots()
  /// (LogicError otherwise, or for a cut outside its interval).
  FrictionConstraints(const ForceProblemSetup& setup, const sip::CutSet& cuts, std::size_t family = 0);

  void linkWithVariables(const nlp::VariableLayout& vars) override;
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override;
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override;
  void jacobianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& pattern) const override;
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const override;
  bool hasHessian() const override { return true; }
  void hessianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& pattern) const override;
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> values) const override;

  /// Keep the current rows' tau (weights) fixed in later setVariables calls, and drop the
  /// critical-point term (derivative tests of the fixed-tau rows). Needs one setVariables before.
  void freezeWeights(bool frozen) { frozen_ = frozen; }

 private:
  // The rows of one slot.
  struct SlotRows {
    constraints::IntervalWeights weights;  ///< value / gradient weights, tau, critical-point data
    std::vector<double> directions;        ///< per row: tangent-plane angle, NaN: the function itself
    Eigen::Index first_row = 0;
    Eigen::Index rows() const { return weights.value.rows(); }
    bool isPlane(Eigen::Index r) const {
      return !directions.empty() && !std::isnan(directions[static_cast<std::size_t>(r)]);
    }
  };

  FrictionConstraints(const ForceProblemSetup& setup, std::vector<SlotRows> slots,
                      std::unique_ptr<constraints::IntervalFormulation> formulation);
  void updateSlot(const IntervalTaylorModel& iv, const PointTaylorModel& point_model, FrictionFunction fn,
                  SlotRows& slot, bool recompute);
  // J = sum_m w_m d g_m / dx * inv over the point's columns (g: fn's coefficients at the cached u).
  void jacobianRow(const PointTaylorModel& point_model, FrictionFunction fn, const double* w, double inv,
                   Eigen::Ref<Eigen::VectorXd> jacobian) const;
  // The same for the linear form a . u.
  void linearJacobianRow(const PointTaylorModel& point_model, const Eigen::Vector3d& a, const double* w, double inv,
                         Eigen::Ref<Eigen::VectorXd> jacobian) const;
  // Adds point_model's part of the Hessian of the Lagrangian (its slots' multipliers) to `hessian`
  // (lower triangle over its columns); returns false if it had none.
  bool pointHessian(const PointTaylorModel& point_model, std::size_t first_slot, Eigen::Ref<const Eigen::VectorXd> lambda,
                    Eigen::Ref<Eigen::MatrixXd> hessian) const;

  const ForceProblemSetup& setup_;
  std::unique_ptr<constraints::IntervalFormulation> formulation_;  // direct rows; null for exchange rows
  int coefficients_ = 0;                                           // K + 1
  std::vector<SlotRows> slots_;
  std::vector<Eigen::Index> jacobian_offset_;  // per row: start of its values (the point's columns)
  std::vector<int> row_interval_, row_point_;  // per row
  Eigen::Index jacobian_count_ = 0;
  Eigen::Index variables_offset_ = 0;  // where kForceVariables starts in x
  bool frozen_ = false;
  bool initialized_ = false;
  bool envelope_ = false;       // settings.envelope_hessian with continuous direct rows
  bool needs_hessian_ = false;  // quadratic rows or critical-point terms
  // Cache of the iterate (sized in the constructor).
  Eigen::VectorXd g_, jacobian_;
  Eigen::MatrixXd u_;                       // 3 x (K+1): the current point's surface-frame force
  std::vector<double> values_;              // one slot's row values (formulation output)
  Eigen::MatrixXd envelope_gradient_;       // max columns x rows: v = d g~'(tau)/dx
  std::vector<double> envelope_curvature_;  // per row: g~''(tau) of an active critical-point term, else 0
  // Scratch of hessianValues (holds nothing between calls).
  mutable Eigen::MatrixXd interval_hessian_, point_hessian_, product_;
};

}  // namespace contacto
