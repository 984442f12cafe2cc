#pragma once
// Boundary checks for non-finite numbers: call at API boundaries, not in inner loops.
#include <cmath>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "contacto/core/error.hpp"

namespace contacto {

inline void requireFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw NumericError(what + ": expected a finite number, got " + std::to_string(v));
}

/// Works on double matrices and on any scalar with an ADL-found isfinite (e.g. Taylor jets,
/// where every coefficient must be finite).
template <class Derived>
void requireFinite(const Eigen::DenseBase<Derived>& m, const std::string& what) {
  using Scalar = typename Derived::Scalar;
  using std::isfinite;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!isfinite(m(i, j))) {
        std::string msg = what + ": non-finite entry (" + std::to_string(i) + ", " + std::to_string(j) + ")";
        if constexpr (std::is_arithmetic_v<Scalar>) msg += " = " + std::to_string(static_cast<double>(m(i, j)));
        throw NumericError(msg);
      }
}

}  // namespace contacto
