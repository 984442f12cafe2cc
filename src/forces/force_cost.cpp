#include "contacto/forces/force_cost.hpp"

#include <string>

#include "contacto/core/error.hpp"

namespace contacto {

ForceCost::ForceCost(const ForceProblemSetup& setup, double scale)
    : nlp::CostTerm("force_integral"), setup_(setup), scale_(scale) {
  gradient_.setZero(setup.numVariables());
}

void ForceCost::linkWithVariables(const nlp::VariableLayout& vars) {
  const nlp::VariableBlock& block = vars.block(kForceVariables);
  if (block.size != setup_.numVariables())
    throw LogicError(std::string("ForceCost: variable set '") + kForceVariables + "' has " +
                     std::to_string(block.size) + " variables, the setup " + std::to_string(setup_.numVariables()));
  variables_offset_ = block.offset;
}

void ForceCost::gradientStructure(const nlp::VariableLayout& /*vars*/, nlp::SparseVectorPattern& pattern) const {
  for (Eigen::Index i = 0; i < setup_.numVariables(); ++i) pattern.add(variables_offset_ + i);
}

void ForceCost::setVariables(Eigen::Ref<const Eigen::VectorXd> all) {
  const auto x = all.segment(variables_offset_, setup_.numVariables());
  // value = sum_i x_i^T A_i x_i + 2 b_i^T x_i + c_i, gradient = 2 (A_i x_i + b_i), per interval.
  const auto& ivs = setup_.intervals();
  const auto& costs = setup_.intervalCosts();
  const double inv = 1.0 / scale_;
  double v = 0.0;
  gradient_.setZero();
  for (std::size_t i = 0; i < ivs.size(); ++i) {
    const auto& iv = ivs[i];
    const auto& ic = costs[i];
    const auto xl = x.segment(iv.first_variable, iv.local_variables);
    auto gl = gradient_.segment(iv.first_variable, iv.local_variables);
    for (Eigen::Index u = 0; u < iv.local_variables; ++u) {
      const double au = ic.A.col(u).dot(xl);  // A symmetric
      v += xl(u) * au + 2.0 * ic.b(u) * xl(u);
      gl(u) += 2.0 * inv * (au + ic.b(u));
    }
    v += ic.c;
  }
  value_ = v * inv;
}

void ForceCost::hessianStructure(const nlp::VariableLayout& /*vars*/, nlp::SparsityPattern& pattern) const {
  std::size_t count = pattern.size();
  for (const auto& iv : setup_.intervals()) count += static_cast<std::size_t>(iv.local_variables * (iv.local_variables + 1) / 2);
  pattern.reserve(count);
  for (const auto& iv : setup_.intervals())
    for (Eigen::Index v = 0; v < iv.local_variables; ++v)
      for (Eigen::Index u = v; u < iv.local_variables; ++u)
        pattern.add(variables_offset_ + iv.first_variable + u, variables_offset_ + iv.first_variable + v);
}

void ForceCost::hessianValues(double objective_factor, Eigen::Ref<Eigen::VectorXd> values) const {
  const auto& ivs = setup_.intervals();
  const auto& costs = setup_.intervalCosts();
  const double f = 2.0 * objective_factor / scale_;
  Eigen::Index out = 0;
  for (std::size_t i = 0; i < ivs.size(); ++i)
    for (Eigen::Index v = 0; v < ivs[i].local_variables; ++v)
      for (Eigen::Index u = v; u < ivs[i].local_variables; ++u) values(out++) = f * costs[i].A(u, v);
}

}  // namespace contacto
