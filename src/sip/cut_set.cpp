#include "contacto/sip/cut_set.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "contacto/core/error.hpp"

namespace contacto::sip {

CutSet::CutSet(const std::vector<std::size_t>& slots_per_family) {
  family_start_.push_back(0);
  for (const std::size_t n : slots_per_family) family_start_.push_back(family_start_.back() + n);
  slots_.resize(family_start_.back());
}

std::size_t CutSet::slotCount(std::size_t family) const {
  if (family >= familyCount())
    throw LogicError("CutSet::slotCount: family " + std::to_string(family) + " of " + std::to_string(familyCount()));
  return family_start_[family + 1] - family_start_[family];
}

std::size_t CutSet::index(std::size_t family, std::size_t slot) const {
  if (slot >= slotCount(family))
    throw LogicError("CutSet: slot " + std::to_string(slot) + " of family " + std::to_string(family) + " (" +
                     std::to_string(slotCount(family)) + " slots)");
  return family_start_[family] + slot;
}

bool CutSet::add(std::size_t family, std::size_t slot, const Cut& cut, double half_width) {
  std::vector<Cut>& list = slots_[index(family, slot)];
  const double same_tau = kSameCutTau * half_width;
  for (const Cut& c : list) {
    const bool same_direction = !(c.hasDirection() && cut.hasDirection()) ||
                                std::abs(std::remainder(c.direction - cut.direction, 2.0 * std::numbers::pi)) <=
                                    kSameCutDirection;
    if (std::abs(c.tau - cut.tau) <= same_tau && same_direction) return false;
  }
  list.push_back(cut);
  return true;
}

Eigen::Index CutSet::rows() const {
  Eigen::Index n = 0;
  for (const auto& list : slots_) n += static_cast<Eigen::Index>(list.size());
  return n;
}

Eigen::Index CutSet::rows(std::size_t family) const {
  Eigen::Index n = 0;
  for (std::size_t s = 0; s < slotCount(family); ++s) n += static_cast<Eigen::Index>(cuts(family, s).size());
  return n;
}

bool CutSet::sameSlots(const CutSet& other) const { return family_start_ == other.family_start_; }

Eigen::VectorXd CutSet::carryMultipliers(const CutSet& earlier, const Eigen::VectorXd& earlier_lambda,
                                         double new_row_magnitude) const {
  if (!(new_row_magnitude >= 0.0 && std::isfinite(new_row_magnitude)))
    throw LogicError("CutSet::carryMultipliers: new_row_magnitude = " + std::to_string(new_row_magnitude) +
                     ": expected a finite number >= 0");
  Eigen::VectorXd lambda = carryMultipliers(earlier, earlier_lambda);
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const auto old_count = static_cast<Eigen::Index>(earlier.slots_[k].size());
    const auto count = static_cast<Eigen::Index>(slots_[k].size());
    double start = -new_row_magnitude;
    for (Eigen::Index r = row; r < row + old_count; ++r) start = std::min(start, lambda[r]);
    lambda.segment(row + old_count, count - old_count).setConstant(start);
    row += count;
  }
  return lambda;
}

Eigen::VectorXd CutSet::carryMultipliers(const CutSet& earlier, const Eigen::VectorXd& earlier_lambda) const {
  if (!sameSlots(earlier))
    throw LogicError("CutSet::carryMultipliers: the earlier cut set has other families or slots");
  const Eigen::Index earlier_rows = earlier.rows();
  const Eigen::Index fixed = earlier_lambda.size() - earlier_rows;
  if (fixed < 0)
    throw LogicError("CutSet::carryMultipliers: " + std::to_string(earlier_lambda.size()) +
                     " multipliers for " + std::to_string(earlier_rows) + " cut rows");
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(rows() + fixed);
  Eigen::Index from = 0, to = 0;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const auto old_count = static_cast<Eigen::Index>(earlier.slots_[k].size());
    if (old_count > static_cast<Eigen::Index>(slots_[k].size()))
      throw LogicError("CutSet::carryMultipliers: slot " + std::to_string(k) + " lost cuts");
    lambda.segment(to, old_count) = earlier_lambda.segment(from, old_count);
    from += old_count;
    to += static_cast<Eigen::Index>(slots_[k].size());
  }
  lambda.tail(fixed) = earlier_lambda.tail(fixed);
  return lambda;
}

std::vector<Eigen::Index> CutSet::rowMap(const CutSet& earlier, Eigen::Index fixed_rows) const {
  if (!sameSlots(earlier)) throw LogicError("CutSet::rowMap: the earlier cut set has other families or slots");
  if (fixed_rows < 0) throw LogicError("CutSet::rowMap: negative fixed rows");
  std::vector<Eigen::Index> map;
  map.reserve(static_cast<std::size_t>(earlier.rows() + fixed_rows));
  Eigen::Index to = 0;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const auto old_count = static_cast<Eigen::Index>(earlier.slots_[k].size());
    if (old_count > static_cast<Eigen::Index>(slots_[k].size()))
      throw LogicError("CutSet::rowMap: slot " + std::to_string(k) + " lost cuts");
    for (Eigen::Index c = 0; c < old_count; ++c) map.push_back(to + c);
    to += static_cast<Eigen::Index>(slots_[k].size());
  }
  for (Eigen::Index f = 0; f < fixed_rows; ++f) map.push_back(to + f);
  return map;
}

}  // namespace contacto::sip
