#pragma once
/// \file
/// The row order of the friction constraints (docs/forces.md "Constraints"): one slot per
/// (interval, contact point, friction function), intervals in time order, points in
/// parametrization order (root surface first), functions in frictionFunctions(model) order. A
/// slot holds the rows of one function on one interval (one for continuous-min, K + 1 for
/// continuous-critical and hull, S for sampled, one per cut for the exchange strategy).
#include <cstddef>
#include <vector>

#include "contacto/contact/friction.hpp"

namespace contacto {

/// One slot: which interval, point and function its rows constrain.
struct FrictionSlot {
  int interval = 0;
  int point = 0;           ///< parametrization index
  int function_index = 0;  ///< index into FrictionSlots::functions()
  FrictionFunction function = FrictionFunction::Normal;
};

/// The slots of a problem with `intervals` intervals and `points` contact points on each.
class FrictionSlots {
 public:
  FrictionSlots() = default;
  FrictionSlots(int intervals, int points, std::vector<FrictionFunction> functions)
      : intervals_(intervals), points_(points), functions_(std::move(functions)) {}

  std::size_t size() const {
    return static_cast<std::size_t>(intervals_) * static_cast<std::size_t>(points_) * functions_.size();
  }
  const std::vector<FrictionFunction>& functions() const { return functions_; }
  /// Slot index of (interval, point, function_index).
  std::size_t index(int interval, int point, int function_index) const {
    return (static_cast<std::size_t>(interval) * static_cast<std::size_t>(points_) + static_cast<std::size_t>(point)) *
               functions_.size() +
           static_cast<std::size_t>(function_index);
  }
  /// The slot at `index` (index < size()).
  FrictionSlot operator[](std::size_t index) const {
    const std::size_t function_count = functions_.size();
    const auto per_interval = static_cast<std::size_t>(points_) * function_count;
    FrictionSlot s;
    s.interval = static_cast<int>(index / per_interval);
    s.point = static_cast<int>((index % per_interval) / function_count);
    s.function_index = static_cast<int>(index % function_count);
    s.function = functions_[static_cast<std::size_t>(s.function_index)];
    return s;
  }

 private:
  int intervals_ = 0;
  int points_ = 0;
  std::vector<FrictionFunction> functions_;
};

}  // namespace contacto
