#pragma once
// A block of constraints g_l <= g(x) <= g_u with a fixed Jacobian (and optional Hessian) sparsity.
#include <string>

#include <Eigen/Core>

#include "contacto/nlp/component.hpp"
#include "contacto/nlp/sparsity.hpp"
#include "contacto/nlp/variable_layout.hpp"

namespace contacto::nlp {

/// A named block of `size()` constraints lower <= g(x) <= upper (use +-infinity for one-sided rows,
/// lower == upper for equalities).
///
/// Contract (called by Problem):
///  - jacobianStructure() once, at Problem::finalize(): rows are LOCAL (0..size()-1), columns are
///    GLOBAL variable indices (use `vars` to find a set's offset). Duplicates are summed.
///  - jacobianValues() fills the values in exactly that order (values.size() == declared count).
///  - hessianStructure() once: the lower triangle (row >= col, global indices) of this block's part
///    of the Hessian of the Lagrangian, sum_i lambda_i * d^2 g_i / dx^2. hessianValues() fills it
///    in that order given this block's multipliers (lambda.size() == size()).
///  - Linear constraints keep the default empty Hessian. A nonlinear block that cannot provide one
///    overrides hasHessian() to return false; the problem then only runs with limited memory.
/// All evaluations use the state cached by setVariables() and must not allocate.
class ConstraintSet : public Component {
 public:
  /// Bounds are validated (same size, lower <= upper, no NaN): contacto::InputError naming the set.
  ConstraintSet(std::string name, Eigen::VectorXd lower, Eigen::VectorXd upper);

  Eigen::Index size() const { return lower_.size(); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  /// g(x) of this block (g.size() == size()).
  virtual void evaluate(Eigen::Ref<Eigen::VectorXd> g) const = 0;
  virtual void jacobianStructure(const VariableLayout& vars, SparsityPattern& pattern) const = 0;
  virtual void jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const = 0;

  virtual bool hasHessian() const { return true; }
  virtual void hessianStructure(const VariableLayout& /*vars*/, SparsityPattern& /*pattern*/) const {}
  virtual void hessianValues(Eigen::Ref<const Eigen::VectorXd> /*lambda*/,
                             Eigen::Ref<Eigen::VectorXd> /*values*/) const {}

 private:
  Eigen::VectorXd lower_, upper_;
};

}  // namespace contacto::nlp
