#include "contacto/sip/interval_constraints.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "contacto/core/error.hpp"

namespace contacto::sip {
namespace {

Eigen::Index slotRows(const IntervalModels& models, const constraints::IntervalFormulation& formulation) {
  return static_cast<Eigen::Index>(models.slotCount()) * formulation.constraintsPerInterval();
}

std::unique_ptr<IntervalModels> checked(std::unique_ptr<IntervalModels> models, const char* what) {
  if (!models) throw LogicError(std::string(what) + ": no models");
  return models;
}

// Sizes per slot once the columns are known.
Eigen::Index maxColumns(const IntervalModels& models) {
  Eigen::Index m = 0;
  for (std::size_t s = 0; s < models.slotCount(); ++s)
    m = std::max(m, static_cast<Eigen::Index>(models.columns(s).size()));
  return m;
}

// Lower triangle of one slot's Hessian block in a fixed order: the coupled pairs only, or every
// pair (the critical-point term -v v^T / g~'' couples all of a slot's columns).
void addHessianStructure(const IntervalModels& models, std::size_t slot, bool every_pair,
                         nlp::SparsityPattern& pattern) {
  const auto columns = models.columns(slot);
  for (std::size_t a = 0; a < columns.size(); ++a)
    for (std::size_t b = 0; b <= a; ++b)
      if (every_pair || models.coupled(slot, static_cast<int>(a), static_cast<int>(b)))
        pattern.add(columns[a], columns[b]);
}

void copyHessianValues(const IntervalModels& models, std::size_t slot, bool every_pair, const Eigen::MatrixXd& block,
                       Eigen::Ref<Eigen::VectorXd> values, Eigen::Index& out) {
  const auto n = models.columns(slot).size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b <= a; ++b)
      if (every_pair || models.coupled(slot, static_cast<int>(a), static_cast<int>(b)))
        values(out++) = block(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
}

}  // namespace

IntervalConstraintSet::IntervalConstraintSet(std::string name, std::unique_ptr<IntervalModels> models,
                                             const constraints::FormulationSettings& formulation,
                                             bool critical_point_hessian)
    : IntervalConstraintSet(std::move(name), checked(std::move(models), "IntervalConstraintSet"), formulation,
                            critical_point_hessian, constraints::makeFormulation(formulation)) {}

IntervalConstraintSet::IntervalConstraintSet(std::string name, std::unique_ptr<IntervalModels> models,
                                             const constraints::FormulationSettings& settings,
                                             bool critical_point_hessian,
                                             std::unique_ptr<constraints::IntervalFormulation> formulation)
    : nlp::ConstraintSet(std::move(name), Eigen::VectorXd::Zero(slotRows(*models, *formulation)),
                         Eigen::VectorXd::Constant(slotRows(*models, *formulation),
                                                   std::numeric_limits<double>::infinity())),
      models_(std::move(models)),
      formulation_(std::move(formulation)),
      critical_point_hessian_(critical_point_hessian),
      rows_per_slot_(formulation_->constraintsPerInterval()) {
  if (settings.order != models_->order())
    throw LogicError("IntervalConstraintSet '" + this->name() + "': formulation of order " +
                     std::to_string(settings.order) + " for models of order " + std::to_string(models_->order()));
  weights_.reserve(models_->slotCount());
  for (std::size_t s = 0; s < models_->slotCount(); ++s) weights_.push_back(formulation_->makeWeights());
  values_.setZero(size());
  coef_.assign(static_cast<std::size_t>(models_->order() + 1), 0.0);
}

void IntervalConstraintSet::linkWithVariables(const nlp::VariableLayout& vars) {
  models_->linkWithVariables(vars);
  const int n = models_->order() + 1;
  dcoef_.clear();
  jacobian_offset_.clear();
  Eigen::Index count = 0;
  for (std::size_t s = 0; s < models_->slotCount(); ++s) {
    const auto m = static_cast<Eigen::Index>(models_->columns(s).size());
    dcoef_.push_back(Eigen::MatrixXd::Zero(n, m));
    jacobian_offset_.push_back(count);
    count += rows_per_slot_ * m;
  }
  jacobian_.setZero(count);
  const Eigen::Index m = maxColumns(*models_);
  block_.setZero(m, m);
  scratch_.setZero(m);
  combined_.assign(static_cast<std::size_t>(n), 0.0);
}

void IntervalConstraintSet::setVariables(Eigen::Ref<const Eigen::VectorXd> x) {
  models_->setVariables(x);
  const bool recompute = !(frozen_ && initialized_);
  const int n = models_->order() + 1;
  for (std::size_t s = 0; s < models_->slotCount(); ++s) {
    Eigen::MatrixXd& dcoef = dcoef_[s];
    models_->coefficients(s, coef_, dcoef);
    const double h = models_->halfWidth(s);
    const Eigen::Index m = dcoef.cols();
    const std::span<double> values(values_.data() + static_cast<Eigen::Index>(s) * rows_per_slot_,
                                   static_cast<std::size_t>(rows_per_slot_));
    const std::span<double> jacobian(jacobian_.data() + jacobian_offset_[s],
                                     static_cast<std::size_t>(rows_per_slot_ * m));
    if (recompute) {
      formulation_->evaluate(-h, h, coef_, dcoef, values, jacobian, weights_[s]);
      continue;
    }
    // Frozen tau: the rows are linear in the coefficients with the value weights.
    const Eigen::MatrixXd& W = weights_[s].value;
    for (int r = 0; r < rows_per_slot_; ++r) {
      double v = 0.0;
      for (int j = 0; j < n; ++j) v += W(r, j) * coef_[static_cast<std::size_t>(j)];
      values[static_cast<std::size_t>(r)] = v;
      for (Eigen::Index k = 0; k < m; ++k) jacobian[static_cast<std::size_t>(r * m + k)] = W.row(r).dot(dcoef.col(k));
    }
  }
  initialized_ = true;
}

void IntervalConstraintSet::jacobianStructure(const nlp::VariableLayout& /*vars*/, nlp::SparsityPattern& pattern) const {
  for (std::size_t s = 0; s < models_->slotCount(); ++s) {
    const auto columns = models_->columns(s);
    for (int r = 0; r < rows_per_slot_; ++r)
      for (const Eigen::Index c : columns) pattern.add(static_cast<Eigen::Index>(s) * rows_per_slot_ + r, c);
  }
}

void IntervalConstraintSet::hessianStructure(const nlp::VariableLayout& /*vars*/, nlp::SparsityPattern& pattern) const {
  if (models_->linear() && !critical_point_hessian_) return;
  for (std::size_t s = 0; s < models_->slotCount(); ++s) addHessianStructure(*models_, s, critical_point_hessian_, pattern);
}

void IntervalConstraintSet::hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda,
                                          Eigen::Ref<Eigen::VectorXd> values) const {
  if (models_->linear() && !critical_point_hessian_) return;
  const int n = models_->order() + 1;
  Eigen::Index out = 0;
  for (std::size_t s = 0; s < models_->slotCount(); ++s) {
    const Eigen::Index m = dcoef_[s].cols();
    auto block = block_.topLeftCorner(m, m);
    block.setZero();
    const constraints::IntervalWeights& w = weights_[s];
    const auto first = static_cast<Eigen::Index>(s) * rows_per_slot_;
    // sum_r lambda_r sum_j W(r, j) d^2 coef_j = sum_j (sum_r lambda_r W(r, j)) d^2 coef_j
    std::fill(combined_.begin(), combined_.end(), 0.0);
    for (int r = 0; r < rows_per_slot_; ++r)
      for (int j = 0; j < n; ++j) combined_[static_cast<std::size_t>(j)] += lambda[first + r] * w.value(r, j);
    models_->addCoefficientHessian(s, combined_, block);
    if (critical_point_hessian_ && !frozen_)
      for (int r = 0; r < rows_per_slot_; ++r)
        constraints::addCriticalPointHessianTerm(w, r, dcoef_[s], lambda[first + r], block, scratch_.head(m));
    copyHessianValues(*models_, s, critical_point_hessian_, block_, values, out);
  }
}

TaylorCoefficientEqualities::TaylorCoefficientEqualities(std::string name, std::unique_ptr<IntervalModels> models)
    : nlp::ConstraintSet(std::move(name),
                         Eigen::VectorXd::Zero(static_cast<Eigen::Index>(models->slotCount()) * (models->order() + 1)),
                         Eigen::VectorXd::Zero(static_cast<Eigen::Index>(models->slotCount()) * (models->order() + 1))),
      models_(checked(std::move(models), "TaylorCoefficientEqualities")) {
  values_.setZero(size());
}

void TaylorCoefficientEqualities::linkWithVariables(const nlp::VariableLayout& vars) {
  models_->linkWithVariables(vars);
  const int n = models_->order() + 1;
  jacobian_offset_.clear();
  Eigen::Index count = 0;
  for (std::size_t s = 0; s < models_->slotCount(); ++s) {
    jacobian_offset_.push_back(count);
    count += n * static_cast<Eigen::Index>(models_->columns(s).size());
  }
  jacobian_.setZero(count);
  const Eigen::Index m = maxColumns(*models_);
  dcoef_.setZero(n, m);
  block_.setZero(m, m);
}

void TaylorCoefficientEqualities::setVariables(Eigen::Ref<const Eigen::VectorXd> x) {
  models_->setVariables(x);
  const int n = models_->order() + 1;
  for (std::size_t s = 0; s < models_->slotCount(); ++s) {
    const auto m = static_cast<Eigen::Index>(models_->columns(s).size());
    auto dcoef = dcoef_.leftCols(m);
    models_->coefficients(s, std::span<double>(values_.data() + static_cast<Eigen::Index>(s) * n, static_cast<std::size_t>(n)),
                          dcoef);
    for (int j = 0; j < n; ++j)
      for (Eigen::Index k = 0; k < m; ++k) jacobian_[jacobian_offset_[s] + j * m + k] = dcoef(j, k);
  }
}

void TaylorCoefficientEqualities::jacobianStructure(const nlp::VariableLayout& /*vars*/,
                                                    nlp::SparsityPattern& pattern) const {
  const int n = models_->order() + 1;
  for (std::size_t s = 0; s < models_->slotCount(); ++s)
    for (int j = 0; j < n; ++j)
      for (const Eigen::Index c : models_->columns(s)) pattern.add(static_cast<Eigen::Index>(s) * n + j, c);
}

void TaylorCoefficientEqualities::hessianStructure(const nlp::VariableLayout& /*vars*/,
                                                   nlp::SparsityPattern& pattern) const {
  if (models_->linear()) return;
  for (std::size_t s = 0; s < models_->slotCount(); ++s) addHessianStructure(*models_, s, false, pattern);
}

void TaylorCoefficientEqualities::hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda,
                                                Eigen::Ref<Eigen::VectorXd> values) const {
  if (models_->linear()) return;
  const int n = models_->order() + 1;
  Eigen::Index out = 0;
  for (std::size_t s = 0; s < models_->slotCount(); ++s) {
    const auto m = static_cast<Eigen::Index>(models_->columns(s).size());
    auto block = block_.topLeftCorner(m, m);
    block.setZero();
    models_->addCoefficientHessian(
        s, std::span<const double>(lambda.data() + static_cast<Eigen::Index>(s) * n, static_cast<std::size_t>(n)), block);
    copyHessianValues(*models_, s, false, block_, values, out);
  }
}

}  // namespace contacto::sip
