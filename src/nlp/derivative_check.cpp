// Central finite differences of a Problem's functions vs. its analytic derivatives.
#include "contacto/nlp/derivative_check.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "contacto/core/error.hpp"

namespace contacto::nlp {

namespace {

void compare(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& fd, bool lower_only, DerivativeError& err) {
  for (Eigen::Index j = 0; j < fd.cols(); ++j)
    for (Eigen::Index i = lower_only ? j : 0; i < fd.rows(); ++i) {
      const double abs = std::abs(analytic(i, j) - fd(i, j));
      if (!(abs <= err.max_abs)) {  // also catches NaN
        err.max_abs = std::isnan(abs) ? INFINITY : abs;
        err.worst_row = i;
        err.worst_col = j;
      }
      err.max_rel = std::max(err.max_rel, std::isnan(abs) ? INFINITY : abs / std::max(1.0, std::abs(fd(i, j))));
    }
}

}  // namespace

double DerivativeCheckResult::maxAbs() const {
  return std::max({gradient.max_abs, jacobian.max_abs, hessian.max_abs});
}
double DerivativeCheckResult::maxRel() const {
  return std::max({gradient.max_rel, jacobian.max_rel, hessian.max_rel});
}

DerivativeCheckResult checkDerivatives(Problem& problem, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                                       double objective_factor, double step) {
  problem.finalize();
  const Eigen::Index n = problem.numVariables(), m = problem.numConstraints();
  if (x.size() != n)
    throw LogicError("checkDerivatives: x has size " + std::to_string(x.size()) + ", expected " + std::to_string(n));
  if (lambda.size() != m)
    throw LogicError("checkDerivatives: lambda has size " + std::to_string(lambda.size()) + ", expected " +
                     std::to_string(m));
  if (!(step > 0.0) || !std::isfinite(step)) throw LogicError("checkDerivatives: step must be > 0");

  Eigen::VectorXd grad(n), g(m), jac_values(problem.jacobianNonZeros());
  // Dense analytic first derivatives at a point.
  auto analytic = [&](const Eigen::VectorXd& at, Eigen::RowVectorXd& grad_out, Eigen::MatrixXd& jac_out) {
    problem.setVariables(at);
    problem.gradient(grad);
    grad_out = grad.transpose();
    problem.jacobianValues(jac_values);
    jac_out.setZero(m, n);
    const auto& s = problem.jacobianStructure();
    for (std::size_t k = 0; k < s.size(); ++k) jac_out(s[k].row, s[k].col) += jac_values[static_cast<Eigen::Index>(k)];
  };

  DerivativeCheckResult result;
  Eigen::RowVectorXd grad0;
  Eigen::MatrixXd jac0;
  analytic(x, grad0, jac0);

  // First derivatives: central differences of f and g.
  Eigen::RowVectorXd grad_fd(n);
  Eigen::MatrixXd jac_fd(m, n);
  Eigen::VectorXd xp = x, gp(m), gm(m);
  for (Eigen::Index j = 0; j < n; ++j) {
    xp[j] = x[j] + step;
    problem.setVariables(xp);
    const double fp = problem.objective();
    problem.constraints(gp);
    xp[j] = x[j] - step;
    problem.setVariables(xp);
    const double fm = problem.objective();
    problem.constraints(gm);
    xp[j] = x[j];
    grad_fd[j] = (fp - fm) / (2 * step);
    jac_fd.col(j) = (gp - gm) / (2 * step);
  }
  compare(grad0, grad_fd, false, result.gradient);
  compare(jac0, jac_fd, false, result.jacobian);

  // Second derivatives: central differences of the analytic gradient of the Lagrangian.
  result.hessian_checked = problem.hasExactHessian();
  if (result.hessian_checked) {
    Eigen::MatrixXd hess_fd(n, n);
    Eigen::RowVectorXd gr_p, gr_m;
    Eigen::MatrixXd j_p, j_m;
    for (Eigen::Index j = 0; j < n; ++j) {
      xp[j] = x[j] + step;
      analytic(xp, gr_p, j_p);
      xp[j] = x[j] - step;
      analytic(xp, gr_m, j_m);
      xp[j] = x[j];
      const Eigen::RowVectorXd lag_p = objective_factor * gr_p + lambda.transpose() * j_p;
      const Eigen::RowVectorXd lag_m = objective_factor * gr_m + lambda.transpose() * j_m;
      hess_fd.col(j) = ((lag_p - lag_m) / (2 * step)).transpose();
    }
    problem.setVariables(x);
    Eigen::VectorXd hess_values(problem.hessianNonZeros());
    problem.hessianValues(objective_factor, lambda, hess_values);
    Eigen::MatrixXd hess(n, n);
    hess.setZero();
    const auto& s = problem.hessianStructure();
    for (std::size_t k = 0; k < s.size(); ++k) hess(s[k].row, s[k].col) += hess_values[static_cast<Eigen::Index>(k)];
    compare(hess, hess_fd, true, result.hessian);
  }
  problem.setVariables(x);
  return result;
}

}  // namespace contacto::nlp
