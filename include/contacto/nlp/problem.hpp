#pragma once
// An NLP  min f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u  assembled from components.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contacto/nlp/constraint_set.hpp"
#include "contacto/nlp/cost_term.hpp"
#include "contacto/nlp/sparsity.hpp"
#include "contacto/nlp/variable_layout.hpp"
#include "contacto/nlp/variable_set.hpp"

namespace contacto::nlp {

/// Owns variable sets, constraint sets and cost terms; assigns offsets (in insertion order) and,
/// at finalize(), concatenates their sparsity structures ONCE and sizes every buffer.
///
/// Duplicate structural entries (the same (row, col) declared twice by one component, or the same
/// Hessian entry declared by several components) are MERGED: the Problem's structures
/// (jacobianStructure(), hessianStructure()) hold each entry once, sorted by (row, col), and the
/// values of duplicates are summed. IPOPT, the derivative checker and users see the same matrix.
///
/// Evaluation (after finalize()): setVariables(x) once per iterate, then any of the evaluations.
/// Evaluations allocate nothing.
class Problem {
 public:
  Problem() = default;
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  // ---- assembly (before finalize) ----
  /// Append a variable set; returns its block (offset, size). Duplicate names: LogicError.
  VariableBlock addVariableSet(VariableSet set);
  /// Append a constraint set (rows follow the previous sets). Returns it.
  ConstraintSet& addConstraintSet(std::unique_ptr<ConstraintSet> set);
  /// Append a cost term. Returns it.
  CostTerm& addCostTerm(std::unique_ptr<CostTerm> term);
  /// Link every component with the final layout (Component::linkWithVariables), then build the
  /// structures and buffers. Idempotent; adding components afterwards throws LogicError.
  /// Throws LogicError if there are no variables or a component declares a bad entry.
  void finalize();
  bool finalized() const { return finalized_; }

  // ---- description ----
  const VariableLayout& variables() const { return layout_; }
  Eigen::Index numVariables() const { return layout_.size(); }
  Eigen::Index numConstraints() const { return num_constraints_; }
  /// Number of merged Jacobian / lower-triangular Hessian nonzeros (after finalize()).
  Eigen::Index jacobianNonZeros() const { return static_cast<Eigen::Index>(jac_structure_.size()); }
  Eigen::Index hessianNonZeros() const { return static_cast<Eigen::Index>(hess_structure_.size()); }
  const std::vector<MatrixEntry>& jacobianStructure() const { return jac_structure_; }
  const std::vector<MatrixEntry>& hessianStructure() const { return hess_structure_; }
  /// True if every component provides its Hessian part (exact Hessian possible).
  bool hasExactHessian() const;

  const Eigen::VectorXd& variableLower() const { return x_lower_; }
  const Eigen::VectorXd& variableUpper() const { return x_upper_; }
  const Eigen::VectorXd& initialValues() const { return x_initial_; }
  const Eigen::VectorXd& constraintLower() const { return g_lower_; }
  const Eigen::VectorXd& constraintUpper() const { return g_upper_; }
  /// Replace the initial values of all variables (size numVariables(), finite) or of one set.
  void setInitialValues(const Eigen::VectorXd& x0);
  void setInitialValues(const std::string& set, const Eigen::VectorXd& values);

  /// Rows of the constraint set `name` in g (LogicError if unknown).
  VariableBlock constraintBlock(const std::string& name) const;
  std::size_t numConstraintSets() const { return constraints_.size(); }
  std::size_t numCostTerms() const { return costs_.size(); }
  const ConstraintSet& constraintSet(std::size_t i) const { return *constraints_.at(i).set; }
  /// Mutable access (e.g. a component's own switches); the structure stays what finalize() built.
  ConstraintSet& constraintSet(std::size_t i) { return *constraints_.at(i).set; }
  const CostTerm& costTerm(std::size_t i) const { return *costs_.at(i).term; }

  // ---- evaluation (after finalize; no allocation) ----
  /// Forward the iterate to every component's cache.
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x);
  /// The iterate last given to setVariables().
  const Eigen::VectorXd& currentVariables() const { return x_; }
  double objective() const;
  void gradient(Eigen::Ref<Eigen::VectorXd> grad);
  void constraints(Eigen::Ref<Eigen::VectorXd> g) const;
  /// Values of jacobianStructure(), in its order.
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> values);
  /// Values of hessianStructure() for objective_factor * f + lambda^T g.
  void hessianValues(double objective_factor, Eigen::Ref<const Eigen::VectorXd> lambda,
                     Eigen::Ref<Eigen::VectorXd> values);

 private:
  struct ConstraintEntry {
    std::unique_ptr<ConstraintSet> set;
    Eigen::Index row_offset = 0;
    Eigen::Index jac_offset = 0, jac_count = 0;    // segment of raw_jac_
    Eigen::Index hess_offset = 0, hess_count = 0;  // segment of raw_hess_
  };
  struct CostEntry {
    std::unique_ptr<CostTerm> term;
    Eigen::Index grad_offset = 0, grad_count = 0;
    Eigen::Index hess_offset = 0, hess_count = 0;
  };
  void requireAssembling(const char* what) const;
  void requireFinalized(const char* what) const;
  void checkSize(Eigen::Index got, Eigen::Index expected, const char* what) const;

  VariableLayout layout_;
  std::vector<VariableSet> variable_sets_;
  std::vector<ConstraintEntry> constraints_;
  std::vector<CostEntry> costs_;
  Eigen::Index num_constraints_ = 0;
  bool finalized_ = false;

  Eigen::VectorXd x_lower_, x_upper_, x_initial_, g_lower_, g_upper_, x_;
  std::vector<MatrixEntry> jac_structure_, hess_structure_;
  // Raw (component-order) values and where each raw entry goes in the merged structure.
  Eigen::VectorXd raw_jac_, raw_hess_, raw_grad_;
  std::vector<Eigen::Index> jac_map_, hess_map_, grad_index_;
};

}  // namespace contacto::nlp
