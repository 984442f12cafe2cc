#pragma once
/// \file
/// The friction constraints of every contact point on every interval as one nlp::ConstraintSet.
/// Per point the functions are (force in the point's surface frame u = (t1.f, t2.f, n.f), affine
/// in x through the setup's Taylor models):
///   exact cone: g_n = u_n >= 0  and  g_c = mu^2 u_n^2 - u_1^2 - u_2^2 >= 0   (quadratic in x)
///   pyramid:    mu' u_n +- u_1 >= 0, mu' u_n +- u_2 >= 0 with mu' = mu / sqrt 2 (inscribed)
/// Each function's Taylor coefficients g_m (truncated Cauchy products) go through the interval's
/// RowWeights: row = sum_m w_m g_m / scale, Jacobian = sum_m w_m dg_m/dx / scale (eq. 17), and
/// the Hessian of the Lagrangian sum_rows lambda d^2 row/dx^2 with
///   d^2 row/dx^2 = sum_m w_m d^2 g_m/dx^2  -  a a^T / g~''(tau)      a = d g~'(tau)/dx
/// (first term: 2 sum_a c_a L_a^T H(w) L_a, H(w)_ij = w_{i+j}; second, the envelope term, only for
/// rows at an interior critical point tau(x) of g~, which moves with x: dtau/dx = -a / g~''; only
/// with settings.envelope_hessian).
/// Rows are ordered interval, point (parametrization order), function, row slot. With a
/// constraint margin delta (settings.constraint_margin) every function sees u_n - delta / mu
/// instead of u_n (ForceProblemSetup::constraintForceCoefficients): a constant shift, so the
/// Jacobian and Hessian formulas are unchanged.
#include <vector>

#include <Eigen/Core>

#include "contacto/forces/force_setup.hpp"
#include "contacto/nlp/constraint_set.hpp"

namespace contacto {

class FrictionConstraints : public nlp::ConstraintSet {
 public:
  /// `setup` must outlive this object. weights: one per interval, or one per (interval, point,
  /// function) in row order (the exchange strategy's fixed points); empty: the setup's
  /// formulation (IntervalTaylorModel::weights).
  /// cone_faces (exact cone only, one list per slot, empty lists for other slots): the cone
  /// slot's rows become the tangent planes mu u_n - cos(theta) u_1 - sin(theta) u_2 >= 0 at the
  /// given angles theta (one per row of its weights), linear in x: the exchange strategy's outer
  /// approximation of the cone, exact in the limit and without the squared cone's vanishing
  /// gradient at f = 0.
  explicit FrictionConstraints(const ForceProblemSetup& setup, std::vector<RowWeights> weights = {},
                               std::vector<std::vector<double>> cone_faces = {});

  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override;
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override;
  void jacobianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& pattern) const override;
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const override;
  bool hasHessian() const override { return true; }
  void hessianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& pattern) const override;
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> values) const override;

  /// Keep the current rows' tau (weights) fixed in later setVariables calls, and drop the
  /// envelope term (derivative tests of the fixed-tau rows). Needs one setVariables before.
  void freezeWeights(bool frozen) { frozen_ = frozen; }

  /// Where a row comes from.
  struct RowInfo {
    int interval = 0, point = 0, function = 0, slot = 0;
  };
  const RowInfo& rowInfo(Eigen::Index row) const { return rows_[static_cast<std::size_t>(row)]; }
  /// tau of a row at the current iterate (NaN for interior hull rows).
  double rowTau(Eigen::Index row) const { return tau_[static_cast<std::size_t>(row)]; }

 private:
  FrictionConstraints(const ForceProblemSetup& setup, std::vector<RowWeights>&& checked,
                      std::vector<std::vector<double>>&& cone_faces, int);
  FrictionConstraints(const ForceProblemSetup& setup, std::vector<RowWeights>&& checked,
                      std::vector<std::vector<double>>&& cone_faces, std::vector<const RowWeights*>&& slots);
  void linearJacobianRow(const PointTaylorModel& pm, const double* comb, const double* w, double scale,
                         Eigen::Ref<Eigen::VectorXd> J) const;
  const ForceProblemSetup& setup_;
  int n_ = 0;                // K + 1
  std::vector<RowWeights> weights_;         // owned weights (may be empty)
  std::vector<const RowWeights*> slots_;    // per (interval, point, function): into weights_ or the setup
  std::vector<double> face_;                // per row: tangent-plane angle, NaN if not a face row
  std::vector<unsigned char> faceSlot_;     // per slot: its rows are tangent planes
  bool hasCone_ = false;
  bool frozen_ = false;
  bool initialized_ = false;
  std::vector<RowInfo> rows_;
  std::vector<Eigen::Index> jacOffset_;  // start of each row's values
  Eigen::Index jacCount_ = 0;
  // Caches (sized in the constructor).
  Eigen::VectorXd x_;
  Eigen::VectorXd g_, jac_;
  std::vector<double> w_, gw_, tau_;     // value / gradient weights rows x (K+1), tau per row
  std::vector<unsigned char> stationary_;  // rows
  Eigen::MatrixXd env_;                  // maxCols x rows: a = d g~'(tau)/dx of stationary rows
  std::vector<double> envCoef_;          // rows: -1 / g~''(tau) (0: no envelope term)
  bool needsHessian_ = false;
  bool envelope_ = false;
  std::vector<double> coeffs_;           // per (interval, point, function): K+1
  mutable Eigen::MatrixXd u_;            // 3 x (K+1) scratch
  mutable Eigen::MatrixXd Hloc_, Hp_, T_;
  void jacobianRow(const PointTaylorModel& pm, PointFunction fn, const double* w, double scale,
                   Eigen::Ref<Eigen::VectorXd> J) const;
};

}  // namespace contacto
