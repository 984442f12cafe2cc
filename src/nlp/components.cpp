// Sparsity patterns, variable sets / layout and the component base classes.
#include <cmath>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/nlp/constraint_set.hpp"
#include "contacto/nlp/cost_term.hpp"
#include "contacto/nlp/sparsity.hpp"
#include "contacto/nlp/variable_layout.hpp"
#include "contacto/nlp/variable_set.hpp"

namespace contacto::nlp {

namespace {

std::string str(Eigen::Index i) { return std::to_string(static_cast<long long>(i)); }

// Shared bound validation of variable and constraint sets.
void checkBounds(const std::string& what, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() != upper.size())
    throw InputError(what + ": lower bounds have size " + str(lower.size()) + " but upper bounds have size " +
                     str(upper.size()));
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]))
      throw InputError(what + ": bound " + str(i) + " is NaN; expected a number or +-infinity");
    if (lower[i] > upper[i])
      throw InputError(what + ": bound " + str(i) + " has lower " + std::to_string(lower[i]) + " > upper " +
                       std::to_string(upper[i]));
    if (lower[i] == INFINITY || upper[i] == -INFINITY)
      throw InputError(what + ": bound " + str(i) + " excludes every finite value");
  }
}

}  // namespace

// ---- SparsityPattern ----
SparsityPattern::SparsityPattern(std::string owner, Eigen::Index rows, Eigen::Index cols, bool lower_triangular)
    : owner_(std::move(owner)), rows_(rows), cols_(cols), lower_triangular_(lower_triangular) {}

void SparsityPattern::reject(Eigen::Index row, Eigen::Index col) const {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_)
    throw LogicError(owner_ + ": sparsity entry (" + str(row) + ", " + str(col) + ") outside the " + str(rows_) +
                     " x " + str(cols_) + " block");
  throw LogicError(owner_ + ": Hessian entry (" + str(row) + ", " + str(col) +
                   ") is above the diagonal; declare the lower triangle only (row >= col)");
}

SparseVectorPattern::SparseVectorPattern(std::string owner, Eigen::Index size) : owner_(std::move(owner)), size_(size) {}

void SparseVectorPattern::add(Eigen::Index i) {
  if (i < 0 || i >= size_)
    throw LogicError(owner_ + ": gradient index " + str(i) + " outside 0.." + str(size_ - 1));
  indices_.push_back(i);
}

void SparseVectorPattern::addAll() {
  indices_.reserve(indices_.size() + static_cast<std::size_t>(size_));
  for (Eigen::Index i = 0; i < size_; ++i) indices_.push_back(i);
}

// ---- VariableSet ----
VariableSet::VariableSet(std::string name, Eigen::Index size)
    : VariableSet(name, Eigen::VectorXd::Constant(size < 0 ? 0 : size, -INFINITY),
                  Eigen::VectorXd::Constant(size < 0 ? 0 : size, INFINITY), Eigen::VectorXd::Zero(size < 0 ? 0 : size)) {
  if (size <= 0) throw InputError("variable set '" + name_ + "': size " + str(size) + ", expected > 0");
}

VariableSet::VariableSet(std::string name, Eigen::VectorXd lower, Eigen::VectorXd upper, Eigen::VectorXd initial)
    : name_(std::move(name)) {
  if (name_.empty()) throw InputError("variable set: empty name");
  setBounds(lower, upper);
  setInitial(initial);
}

void VariableSet::setBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const std::string what = "variable set '" + name_ + "'";
  checkBounds(what, lower, upper);
  if (initial_.size() != 0 && lower.size() != initial_.size())
    throw InputError(what + ": bounds have size " + str(lower.size()) + ", expected " + str(initial_.size()));
  lower_ = lower;
  upper_ = upper;
}

void VariableSet::setInitial(const Eigen::VectorXd& initial) {
  const std::string what = "variable set '" + name_ + "'";
  if (initial.size() != lower_.size())
    throw InputError(what + ": initial values have size " + str(initial.size()) + ", expected " + str(lower_.size()));
  for (Eigen::Index i = 0; i < initial.size(); ++i)
    if (!std::isfinite(initial[i]))
      throw InputError(what + ": initial value " + str(i) + " is not finite");
  initial_ = initial;
}

// ---- VariableLayout ----
const VariableBlock& VariableLayout::append(const std::string& name, Eigen::Index size) {
  for (const auto& b : blocks_)
    if (b.name == name) throw LogicError("variable set '" + name + "' added twice");
  blocks_.push_back({name, size_, size});
  size_ += size;
  return blocks_.back();
}

const VariableBlock& VariableLayout::block(const std::string& name) const {
  for (const auto& b : blocks_)
    if (b.name == name) return b;
  std::string known;
  for (const auto& b : blocks_) known += (known.empty() ? "" : ", ") + b.name;
  throw LogicError("unknown variable set '" + name + "' (known: " + (known.empty() ? "none" : known) + ")");
}

// ---- ConstraintSet / CostTerm ----
ConstraintSet::ConstraintSet(std::string name, Eigen::VectorXd lower, Eigen::VectorXd upper)
    : Component(std::move(name)), lower_(std::move(lower)), upper_(std::move(upper)) {
  checkBounds("constraint set '" + this->name() + "'", lower_, upper_);
  if (lower_.size() == 0) throw InputError("constraint set '" + this->name() + "': no constraints (size 0)");
}

void CostTerm::gradientStructure(const VariableLayout& /*vars*/, SparseVectorPattern& pattern) const {
  pattern.addAll();
}

}  // namespace contacto::nlp
