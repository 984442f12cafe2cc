#pragma once
// A term of the objective f(x) = sum of cost terms.
#include <string>

#include <Eigen/Core>

#include "contacto/nlp/component.hpp"
#include "contacto/nlp/sparsity.hpp"
#include "contacto/nlp/variable_layout.hpp"

namespace contacto::nlp {

/// One additive term of the objective.
///
/// Contract (called by Problem):
///  - gradientStructure() once: the global indices of the gradient's nonzeros. The default declares
///    a dense gradient (0..n-1 in order). gradientValues() fills them in that order.
///  - hessianStructure() once: lower triangle (row >= col, global indices) of d^2 f / dx^2;
///    hessianValues(objective_factor, values) fills objective_factor * those entries in order.
///  - A term without second derivatives overrides hasHessian() to return false (limited memory only).
/// All evaluations use the state cached by setVariables() and must not allocate.
class CostTerm : public Component {
 public:
  using Component::Component;

  virtual double value() const = 0;
  virtual void gradientStructure(const VariableLayout& vars, SparseVectorPattern& pattern) const;
  virtual void gradientValues(Eigen::Ref<Eigen::VectorXd> values) const = 0;

  virtual bool hasHessian() const { return true; }
  virtual void hessianStructure(const VariableLayout& /*vars*/, SparsityPattern& /*pattern*/) const {}
  virtual void hessianValues(double /*objective_factor*/, Eigen::Ref<Eigen::VectorXd> /*values*/) const {}
};

}  // namespace contacto::nlp
