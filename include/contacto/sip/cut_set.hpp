#pragma once
/// \file
/// The rows of an exchange method (docs/architecture.md, "sip"): for every slot of every family of
/// semi-infinite constraints, the points where a row has been placed so far. The CutSet IS the row
/// order of every finite subproblem: families in order, each family's slots in order, each slot's
/// cuts in the order they were added. Warm starts carry multipliers across rounds through it.
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace contacto::sip {

/// Where one row of a semi-infinite constraint g(x, t) >= 0 is placed: at tau = t - t_mid in the
/// slot's interval [-h, h] and, for families whose rows are supporting planes of a convex set (the
/// friction cone's tangent planes), the plane's direction angle [rad]; NaN when the family has none.
struct Cut {
  double tau = 0.0;
  double direction = std::numeric_limits<double>::quiet_NaN();
  bool hasDirection() const { return !std::isnan(direction); }
};

/// Two cuts closer than this are the same row. The exchange adds a cut where the model's margin is
/// below -tolerance; IPOPT's feasibility tolerance can leave it there at an existing row, and a
/// second copy of that row would change nothing but the KKT system's conditioning.
inline constexpr double kSameCutTau = 1e-6;        ///< relative to the interval's half-width h
inline constexpr double kSameCutDirection = 1e-6;  ///< rad, compared modulo 2 pi

/// The cuts of every (family, slot), in row order.
class CutSet {
 public:
  /// No family (the result of a solve that used no exchange).
  CutSet() = default;
  /// One empty cut list per slot: slots_per_family[f] slots in family f.
  explicit CutSet(const std::vector<std::size_t>& slots_per_family);

  std::size_t familyCount() const { return family_start_.empty() ? 0 : family_start_.size() - 1; }
  std::size_t slotCount(std::size_t family) const;
  /// The cuts of one slot, in row order.
  const std::vector<Cut>& cuts(std::size_t family, std::size_t slot) const { return slots_[index(family, slot)]; }
  /// Appends `cut` unless the slot holds the same one (kSameCutTau * half_width in tau, and
  /// kSameCutDirection when both have a direction). Returns true if it was added.
  bool add(std::size_t family, std::size_t slot, const Cut& cut, double half_width);

  /// Rows of all families (the number of cuts).
  Eigen::Index rows() const;
  /// Rows of one family.
  Eigen::Index rows(std::size_t family) const;
  /// True when both have the same families and slot counts (rows may differ).
  bool sameSlots(const CutSet& other) const;

  /// Multipliers for this set's rows from those of `earlier`, whose every slot holds a prefix of
  /// this set's cuts in that slot (the exchange only appends): a row present in `earlier` keeps
  /// its multiplier, a new row starts at 0. Rows past the cut rows (fixed rows of the subproblem,
  /// the same in both) are copied. earlier_lambda.size() == earlier.rows() + fixed rows;
  /// LogicError when `earlier` is not a prefix of this set.
  Eigen::VectorXd carryMultipliers(const CutSet& earlier, const Eigen::VectorXd& earlier_lambda) const;
  /// The same, except that a new row starts at the multiplier of its slot's most active carried
  /// row, or at -new_row_magnitude when that is smaller in magnitude (the rows are g >= lower:
  /// IPOPT's multiplier of an active row is <= 0, a carried positive one does not count).
  /// new_row_magnitude >= 0 (0 with no active row in the slot: the overload above).
  Eigen::VectorXd carryMultipliers(const CutSet& earlier, const Eigen::VectorXd& earlier_lambda,
                                   double new_row_magnitude) const;
  /// The same correspondence as row indices: for every row of `earlier` (its cut rows, then
  /// `fixed_rows` fixed rows), its index in this set's rows. LogicError as carryMultipliers.
  std::vector<Eigen::Index> rowMap(const CutSet& earlier, Eigen::Index fixed_rows) const;

 private:
  std::size_t index(std::size_t family, std::size_t slot) const;
  std::vector<std::size_t> family_start_;  // first slot of each family, plus the end
  std::vector<std::vector<Cut>> slots_;
};

}  // namespace contacto::sip
