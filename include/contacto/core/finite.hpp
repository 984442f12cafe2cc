#pragma once
// Boundary checks for non-finite numbers: call at API boundaries, not in inner loops.
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "contacto/core/error.hpp"

namespace contacto {

inline void requireFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw NumericError(what + ": expected a finite number, got " + std::to_string(v));
}

template <class Derived>
void requireFinite(const Eigen::DenseBase<Derived>& m, const std::string& what) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(static_cast<double>(m(i, j))))
        throw NumericError(what + ": non-finite entry (" + std::to_string(i) + ", " + std::to_string(j) +
                           ") = " + std::to_string(static_cast<double>(m(i, j))));
}

}  // namespace contacto
