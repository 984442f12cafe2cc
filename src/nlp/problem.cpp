// Problem assembly (offsets, merged structures, buffers) and evaluation.
#include "contacto/nlp/problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "contacto/core/error.hpp"

namespace contacto::nlp {

namespace {

std::string str(Eigen::Index i) { return std::to_string(static_cast<long long>(i)); }

// Merge duplicate entries: `raw` in component order -> unique entries sorted by (row, col) and, for
// each raw entry, its slot in the merged list. One stable counting sort by row, then per row the
// distinct columns (a per-column stamp: the merged slot of the current row's entry) sorted:
// linear in the number of entries plus a small sort per row, with one index array of 4-byte
// entries instead of two counting sorts over 8-byte index arrays (perf of BM_ForceSetup, the
// direct-row force problem's 89k Hessian entries: mergeEntries' own share 12 % -> 7 % of the
// samples; the whole benchmark's CPU time did not move beyond the noise, see docs/benchmarks.md).
void mergeEntries(const std::vector<MatrixEntry>& raw, std::vector<MatrixEntry>& merged,
                  std::vector<Eigen::Index>& map) {
  Eigen::Index rows = 0, cols = 0;
  for (const MatrixEntry& e : raw) {
    rows = std::max(rows, e.row + 1);
    cols = std::max(cols, e.col + 1);
  }
  std::vector<std::size_t> start(static_cast<std::size_t>(rows) + 1, 0);
  for (const MatrixEntry& e : raw) ++start[static_cast<std::size_t>(e.row) + 1];
  for (std::size_t r = 1; r < start.size(); ++r) start[r] += start[r - 1];
  if (raw.size() > std::numeric_limits<std::uint32_t>::max())
    throw LogicError("Problem::finalize: more than 2^32 structural entries");
  std::vector<std::uint32_t> by_row(raw.size());
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < raw.size(); ++k)
      by_row[next[static_cast<std::size_t>(raw[k].row)]++] = static_cast<std::uint32_t>(k);
  }
  merged.clear();
  map.assign(raw.size(), 0);
  std::vector<Eigen::Index> slot(static_cast<std::size_t>(cols), -1);  // merged slot of (current row, col)
  for (std::size_t r = 0; r + 1 < start.size(); ++r) {
    const auto first = static_cast<Eigen::Index>(merged.size());
    for (std::size_t i = start[r]; i < start[r + 1]; ++i) {
      Eigen::Index& s = slot[static_cast<std::size_t>(raw[by_row[i]].col)];
      if (s < first) {  // the column's first entry in this row
        s = static_cast<Eigen::Index>(merged.size());
        merged.push_back(raw[by_row[i]]);
      }
    }
    std::sort(merged.begin() + first, merged.end(),
              [](const MatrixEntry& x, const MatrixEntry& y) { return x.col < y.col; });
    for (auto j = static_cast<std::size_t>(first); j < merged.size(); ++j)
      slot[static_cast<std::size_t>(merged[j].col)] = static_cast<Eigen::Index>(j);
    for (std::size_t i = start[r]; i < start[r + 1]; ++i)
      map[by_row[i]] = slot[static_cast<std::size_t>(raw[by_row[i]].col)];
  }
}

}  // namespace

void Problem::requireAssembling(const char* what) const {
  if (finalized_) throw LogicError(std::string("Problem::") + what + ": the problem is already finalized");
}

void Problem::requireFinalized(const char* what) const {
  if (!finalized_) throw LogicError(std::string("Problem::") + what + ": call finalize() first");
}

void Problem::checkSize(Eigen::Index got, Eigen::Index expected, const char* what) const {
  if (got != expected)
    throw LogicError(std::string("Problem::") + what + ": size " + str(got) + ", expected " + str(expected));
}

VariableBlock Problem::addVariableSet(VariableSet set) {
  requireAssembling("addVariableSet");
  const VariableBlock block = layout_.append(set.name(), set.size());
  variable_sets_.push_back(std::move(set));
  return block;
}

ConstraintSet& Problem::addConstraintSet(std::unique_ptr<ConstraintSet> set) {
  requireAssembling("addConstraintSet");
  if (!set) throw LogicError("Problem::addConstraintSet: null constraint set");
  for (const auto& c : constraints_)
    if (c.set->name() == set->name()) throw LogicError("constraint set '" + set->name() + "' added twice");
  ConstraintEntry entry;
  entry.row_offset = num_constraints_;
  num_constraints_ += set->size();
  entry.set = std::move(set);
  constraints_.push_back(std::move(entry));
  return *constraints_.back().set;
}

CostTerm& Problem::addCostTerm(std::unique_ptr<CostTerm> term) {
  requireAssembling("addCostTerm");
  if (!term) throw LogicError("Problem::addCostTerm: null cost term");
  costs_.push_back({std::move(term)});
  return *costs_.back().term;
}

void Problem::finalize() {
  if (finalized_) return;
  const Eigen::Index n = layout_.size();
  if (n == 0) throw LogicError("Problem::finalize: no variables");
  const Eigen::Index m = num_constraints_;

  x_lower_.resize(n);
  x_upper_.resize(n);
  x_initial_.resize(n);
  for (std::size_t i = 0; i < variable_sets_.size(); ++i) {
    const auto& b = layout_.blocks()[i];
    x_lower_.segment(b.offset, b.size) = variable_sets_[i].lower();
    x_upper_.segment(b.offset, b.size) = variable_sets_[i].upper();
    x_initial_.segment(b.offset, b.size) = variable_sets_[i].initial();
  }
  x_ = x_initial_;
  g_lower_.resize(m);
  g_upper_.resize(m);

  for (auto& c : constraints_) c.set->linkWithVariables(layout_);
  for (auto& c : costs_) c.term->linkWithVariables(layout_);

  std::vector<MatrixEntry> raw_jac, raw_hess;
  for (auto& c : constraints_) {
    const ConstraintSet& set = *c.set;
    g_lower_.segment(c.row_offset, set.size()) = set.lower();
    g_upper_.segment(c.row_offset, set.size()) = set.upper();

    SparsityPattern jac("constraint set '" + set.name() + "' Jacobian", set.size(), n, false);
    set.jacobianStructure(layout_, jac);
    c.jac_offset = static_cast<Eigen::Index>(raw_jac.size());
    c.jac_count = static_cast<Eigen::Index>(jac.size());
    for (const auto& e : jac.entries()) raw_jac.push_back({e.row + c.row_offset, e.col});

    SparsityPattern hess("constraint set '" + set.name() + "' Hessian", n, n, true);
    if (set.hasHessian()) set.hessianStructure(layout_, hess);
    c.hess_offset = static_cast<Eigen::Index>(raw_hess.size());
    c.hess_count = static_cast<Eigen::Index>(hess.size());
    raw_hess.insert(raw_hess.end(), hess.entries().begin(), hess.entries().end());
  }
  std::vector<Eigen::Index> grad_index;
  for (auto& c : costs_) {
    const CostTerm& term = *c.term;
    SparseVectorPattern grad("cost term '" + term.name() + "' gradient", n);
    term.gradientStructure(layout_, grad);
    c.grad_offset = static_cast<Eigen::Index>(grad_index.size());
    c.grad_count = static_cast<Eigen::Index>(grad.count());
    grad_index.insert(grad_index.end(), grad.indices().begin(), grad.indices().end());

    SparsityPattern hess("cost term '" + term.name() + "' Hessian", n, n, true);
    if (term.hasHessian()) term.hessianStructure(layout_, hess);
    c.hess_offset = static_cast<Eigen::Index>(raw_hess.size());
    c.hess_count = static_cast<Eigen::Index>(hess.size());
    raw_hess.insert(raw_hess.end(), hess.entries().begin(), hess.entries().end());
  }

  mergeEntries(raw_jac, jac_structure_, jac_map_);
  mergeEntries(raw_hess, hess_structure_, hess_map_);
  grad_index_ = std::move(grad_index);
  raw_jac_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(raw_jac.size()));
  raw_hess_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(raw_hess.size()));
  raw_grad_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(grad_index_.size()));
  finalized_ = true;
}

bool Problem::hasExactHessian() const {
  for (const auto& c : constraints_)
    if (!c.set->hasHessian()) return false;
  for (const auto& c : costs_)
    if (!c.term->hasHessian()) return false;
  return true;
}

void Problem::setInitialValues(const Eigen::VectorXd& x0) {
  requireFinalized("setInitialValues");
  checkSize(x0.size(), numVariables(), "setInitialValues");
  for (Eigen::Index i = 0; i < x0.size(); ++i)
    if (!std::isfinite(x0[i])) throw InputError("Problem::setInitialValues: entry " + str(i) + " is not finite");
  x_initial_ = x0;
}

void Problem::setInitialValues(const std::string& set, const Eigen::VectorXd& values) {
  const VariableBlock& b = layout_.block(set);
  if (!finalized_) {
    for (auto& vs : variable_sets_)
      if (vs.name() == set) vs.setInitial(values);
    return;
  }
  checkSize(values.size(), b.size, "setInitialValues");
  Eigen::VectorXd x0 = x_initial_;
  x0.segment(b.offset, b.size) = values;
  setInitialValues(x0);
}

VariableBlock Problem::constraintBlock(const std::string& name) const {
  for (const auto& c : constraints_)
    if (c.set->name() == name) return {name, c.row_offset, c.set->size()};
  throw LogicError("unknown constraint set '" + name + "'");
}

void Problem::setVariables(Eigen::Ref<const Eigen::VectorXd> x) {
  requireFinalized("setVariables");
  checkSize(x.size(), numVariables(), "setVariables");
  x_ = x;
  for (auto& c : constraints_) c.set->setVariables(x_);
  for (auto& c : costs_) c.term->setVariables(x_);
}

double Problem::objective() const {
  double f = 0.0;
  for (const auto& c : costs_) f += c.term->value();
  return f;
}

void Problem::gradient(Eigen::Ref<Eigen::VectorXd> grad) {
  checkSize(grad.size(), numVariables(), "gradient");
  for (auto& c : costs_) c.term->gradientValues(raw_grad_.segment(c.grad_offset, c.grad_count));
  grad.setZero();
  for (std::size_t k = 0; k < grad_index_.size(); ++k) grad[grad_index_[k]] += raw_grad_[static_cast<Eigen::Index>(k)];
}

void Problem::constraints(Eigen::Ref<Eigen::VectorXd> g) const {
  checkSize(g.size(), numConstraints(), "constraints");
  for (const auto& c : constraints_) c.set->evaluate(g.segment(c.row_offset, c.set->size()));
}

void Problem::jacobianValues(Eigen::Ref<Eigen::VectorXd> values) {
  checkSize(values.size(), jacobianNonZeros(), "jacobianValues");
  for (auto& c : constraints_) c.set->jacobianValues(raw_jac_.segment(c.jac_offset, c.jac_count));
  values.setZero();
  for (std::size_t k = 0; k < jac_map_.size(); ++k) values[jac_map_[k]] += raw_jac_[static_cast<Eigen::Index>(k)];
}

void Problem::hessianValues(double objective_factor, Eigen::Ref<const Eigen::VectorXd> lambda,
                            Eigen::Ref<Eigen::VectorXd> values) {
  checkSize(values.size(), hessianNonZeros(), "hessianValues");
  checkSize(lambda.size(), numConstraints(), "hessianValues (lambda)");
  for (auto& c : constraints_)
    if (c.hess_count > 0)
      c.set->hessianValues(lambda.segment(c.row_offset, c.set->size()), raw_hess_.segment(c.hess_offset, c.hess_count));
  for (auto& c : costs_)
    if (c.hess_count > 0) c.term->hessianValues(objective_factor, raw_hess_.segment(c.hess_offset, c.hess_count));
  values.setZero();
  for (std::size_t k = 0; k < hess_map_.size(); ++k) values[hess_map_[k]] += raw_hess_[static_cast<Eigen::Index>(k)];
}

}  // namespace contacto::nlp
