#pragma once
/// \file
/// The cost of the force problem as one nlp::CostTerm: sum over intervals of the exact integral
/// of |f(t)|^2 from its order-K Taylor model (a polynomial of degree 2K in tau:
/// integral tau^n over [-h, h] = 2 h^(n+1) / (n+1) for even n), plus the regularization
/// integral |f~''|^2; both quadratic in x with a constant Hessian (ForceProblemSetup::IntervalCost).
/// Divided by `scale` (W^2 T k) so that IPOPT sees an O(1) objective. The columns are those of the
/// variable set kForceVariables, wherever the layout puts it.
#include <Eigen/Core>

#include "contacto/forces/force_setup.hpp"
#include "contacto/nlp/cost_term.hpp"

namespace contacto {

class ForceCost : public nlp::CostTerm {
 public:
  ForceCost(const ForceProblemSetup& setup, double scale);

  void linkWithVariables(const nlp::VariableLayout& vars) override;
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override;
  double value() const override { return value_; }
  void gradientStructure(const nlp::VariableLayout& vars, nlp::SparseVectorPattern& pattern) const override;
  void gradientValues(Eigen::Ref<Eigen::VectorXd> values) const override { values = gradient_; }
  bool hasHessian() const override { return true; }
  void hessianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& pattern) const override;
  void hessianValues(double objective_factor, Eigen::Ref<Eigen::VectorXd> values) const override;
  double scale() const { return scale_; }

 private:
  const ForceProblemSetup& setup_;
  double scale_;
  Eigen::Index variables_offset_ = 0;  // where kForceVariables starts in x
  double value_ = 0.0;
  Eigen::VectorXd gradient_;  // over the force variables
};

}  // namespace contacto
