#pragma once
/// \file
/// Boundary rest conditions of a joint trajectory in normalized time (TRAJECTORY.md: Q_s = Q_ss = 0
/// at s = 0 and s = 1): linear equalities in the control points, one row per (joint, end,
/// derivative order). On a clamped spline only the first (last) p + 1 control points act at s = 0
/// (s = 1), so each row has p + 1 nonzeros, the same for every joint.
#include <vector>

#include <Eigen/Core>

#include "contacto/spline/bspline.hpp"

namespace contacto {

/// sum_k coefficients[k] P_{first + k, joint} = 0 for every joint (the derivative `order` of Q at `s`).
struct RestRow {
  double s = 0.0;
  int order = 1;
  int first = 0;
  Eigen::VectorXd coefficients;  ///< p + 1 basis-function derivatives at s
};

/// Rows for the derivative orders 1..max_order (2: velocity and acceleration) at both ends of
/// `q` (InputError if max_order < 1 or > degree). Order of the rows: s = t0 first, by order.
std::vector<RestRow> restRows(const BSpline& q, int max_order = 2);

}  // namespace contacto
