#pragma once
/// \file
/// "g_s(x, t) >= 0 for every t of slot s's interval" as NLP rows through a formulation of the
/// constraints layer (the direct rows, paper Sec. IV), for any model of g: the Sec. II two-link
/// demo uses it, and so can any new family of interval constraints (joint limits, torques...).
///
/// A model gives, per slot (an interval and a function), the K + 1 Taylor coefficients of g~ in
/// tau in [-h, h] and their derivatives with respect to the variables it depends on (its
/// columns, found through the variable layout). The constraint set turns each slot into the
/// formulation's rows: value sum_j W_j coef_j, Jacobian sum_j G_j dcoef_j/dx, Hessian of the
/// Lagrangian sum_rows lambda sum_j W_j d^2 coef_j/dx^2 (plus, optionally, the critical-point
/// term of constraints/formulation.hpp, which makes the continuous formulations' Hessian exact).
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contacto/constraints/formulation.hpp"
#include "contacto/nlp/constraint_set.hpp"

namespace contacto::sip {

/// Taylor models of g_s(x, tau) on every slot s, tau in [-h_s, h_s].
class IntervalModels {
 public:
  virtual ~IntervalModels() = default;
  virtual int order() const = 0;  ///< K: coefficients 0..K
  virtual std::size_t slotCount() const = 0;
  virtual double halfWidth(std::size_t slot) const = 0;
  /// Find the variable sets the models depend on (called once, from the constraint set's
  /// Component::linkWithVariables) and fix every slot's columns.
  virtual void linkWithVariables(const nlp::VariableLayout& vars) = 0;
  /// The global columns slot s depends on, strictly increasing (after linkWithVariables).
  virtual std::span<const Eigen::Index> columns(std::size_t slot) const = 0;
  /// Cache the models at the full variable vector x (inside IPOPT callbacks: no allocation).
  virtual void setVariables(Eigen::Ref<const Eigen::VectorXd> x) = 0;
  /// coef (K + 1) and dcoef = d coef / dx over columns(slot) ((K + 1) x columns) at the cached x.
  virtual void coefficients(std::size_t slot, std::span<double> coef, Eigen::Ref<Eigen::MatrixXd> dcoef) const = 0;
  /// True when every coefficient is linear (or affine) in x: no Hessian.
  virtual bool linear() const { return false; }
  /// False when d^2 coef / (dx_a dx_b) = 0 for all coefficients (local columns a >= b): the pair
  /// is left out of the Hessian's structure.
  virtual bool coupled(std::size_t slot, int a, int b) const {
    (void)slot, (void)a, (void)b;
    return true;
  }
  /// hessian (columns x columns, lower triangle a >= b) += sum_j weights[j] d^2 coef_j / dx_a dx_b.
  virtual void addCoefficientHessian(std::size_t slot, std::span<const double> weights,
                                     Eigen::Ref<Eigen::MatrixXd> hessian) const {
    (void)slot, (void)weights, (void)hessian;
  }
};

/// The formulation's rows of every slot, in slot order (lower bound 0).
class IntervalConstraintSet final : public nlp::ConstraintSet {
 public:
  /// critical_point_hessian: add the critical-point term at moving interior critical points (the
  /// exact Hessian of continuous-min and of continuous-critical's real critical rows); off: the
  /// fixed-tau Hessian sum_j W_j d^2 coef_j.
  IntervalConstraintSet(std::string name, std::unique_ptr<IntervalModels> models,
                        const constraints::FormulationSettings& formulation, bool critical_point_hessian = false);

  void linkWithVariables(const nlp::VariableLayout& vars) override;
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override;
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = values_; }
  void jacobianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& pattern) const override;
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const override { values = jacobian_; }
  void hessianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& pattern) const override;
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> values) const override;

  /// Keep the rows' current tau in later setVariables calls (value weights for the Jacobian, no
  /// critical-point term): derivative tests of the fixed-tau rows. Needs one setVariables before.
  void freezeWeights(bool frozen) { frozen_ = frozen; }
  const IntervalModels& models() const { return *models_; }

 private:
  IntervalConstraintSet(std::string name, std::unique_ptr<IntervalModels> models,
                        const constraints::FormulationSettings& settings, bool critical_point_hessian,
                        std::unique_ptr<constraints::IntervalFormulation> formulation);
  std::unique_ptr<IntervalModels> models_;
  std::unique_ptr<constraints::IntervalFormulation> formulation_;
  bool critical_point_hessian_;
  bool frozen_ = false;
  bool initialized_ = false;
  int rows_per_slot_;
  std::vector<constraints::IntervalWeights> weights_;  // per slot
  std::vector<Eigen::MatrixXd> dcoef_;                 // per slot: (K + 1) x columns
  std::vector<Eigen::Index> jacobian_offset_;          // per slot
  Eigen::VectorXd values_, jacobian_;
  std::vector<double> coef_;
  // Scratch of hessianValues (holds nothing between calls).
  mutable Eigen::MatrixXd block_;
  mutable Eigen::VectorXd scratch_;
  mutable std::vector<double> combined_;
};

/// "Every Taylor coefficient of g_s equals 0" on every slot (K + 1 equality rows per slot, in
/// slot order): the equality g = 0 held over each interval as coefficient equations.
class TaylorCoefficientEqualities final : public nlp::ConstraintSet {
 public:
  TaylorCoefficientEqualities(std::string name, std::unique_ptr<IntervalModels> models);

  void linkWithVariables(const nlp::VariableLayout& vars) override;
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override;
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = values_; }
  void jacobianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& pattern) const override;
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const override { values = jacobian_; }
  void hessianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& pattern) const override;
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> values) const override;

 private:
  std::unique_ptr<IntervalModels> models_;
  std::vector<Eigen::Index> jacobian_offset_;
  Eigen::VectorXd values_, jacobian_;
  Eigen::MatrixXd dcoef_;
  mutable Eigen::MatrixXd block_;
};

}  // namespace contacto::sip
