#pragma once
// Central finite differences, the independent reference for hand-written derivatives.
#include <functional>

#include <Eigen/Core>

namespace contacto::testing {

/// Jacobian of f: R^n -> R^m at x by central differences with step h (error O(h^2)).
inline Eigen::MatrixXd centralJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                       const Eigen::VectorXd& x, double h = 1e-6) {
  Eigen::VectorXd xp = x, xm = x;
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    xp[j] = x[j] + h;
    xm[j] = x[j] - h;
    J.col(j) = (f(xp) - f(xm)) / (2 * h);
    xp[j] = xm[j] = x[j];
  }
  return J;
}

}  // namespace contacto::testing
