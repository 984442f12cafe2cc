#include "contacto/motion/constrained_least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "contacto/core/error.hpp"

namespace contacto {

const char* toString(IkStatus status) {
  switch (status) {
    case IkStatus::Converged: return "converged";
    case IkStatus::Infeasible: return "infeasible";
    case IkStatus::MaxIterations: return "max_iterations";
    case IkStatus::NumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

bool allFinite(const VectorXd& v) { return v.allFinite(); }

struct Evaluation {
  VectorXd rh, rs;
  MatrixXd Jh, Js;
  double theta = 0.0;  // |r_h|_2
  double soft = 0.0;   // 1/2 |r_s|^2
};

/// Step on the free variables (see the header for the formulas).
VectorXd computeStep(const Evaluation& e, const std::vector<Index>& free, const IkSettings& s, bool with_soft,
                     double soft_damping) {
  const Index nf = static_cast<Index>(free.size());
  const Index m = e.rh.size();
  const Index p = e.rs.size();
  VectorXd dx = VectorXd::Zero(e.Jh.cols());
  if (nf == 0) return dx;
  MatrixXd Jh(m, nf), Js(p, nf);
  for (Index k = 0; k < nf; ++k) {
    Jh.col(k) = e.Jh.col(free[k]);
    Js.col(k) = e.Js.col(free[k]);
  }
  VectorXd step = VectorXd::Zero(nf);
  MatrixXd Z;
  if (m > 0) {
    const double mu = s.damping * e.theta * e.theta + s.min_damping;
    MatrixXd A = Jh * Jh.transpose();
    A.diagonal().array() += mu;
    step = -Jh.transpose() * A.ldlt().solve(e.rh);
    // Null space of J_h: the trailing columns of Q in J_h^T P = Q R.
    Eigen::ColPivHouseholderQR<MatrixXd> qr(Jh.transpose());
    qr.setThreshold(1e-10);
    const Index rank = qr.rank();
    const MatrixXd Q = qr.householderQ();
    Z = Q.rightCols(nf - rank);
  } else {
    Z = MatrixXd::Identity(nf, nf);
  }
  if (with_soft && p > 0 && Z.cols() > 0) {
    const MatrixXd A = Js * Z;
    const VectorXd b = e.rs + Js * step;
    MatrixXd N = A.transpose() * A;
    // Relative Levenberg damping of the soft step: the Gauss–Newton model ignores the curvature of
    // the hard manifold (the constraint part of the Lagrangian Hessian), which can make it overshoot.
    N.diagonal().array() += 1e-12 + soft_damping * N.diagonal().mean();
    step += Z * N.ldlt().solve(-A.transpose() * b);
  }
  for (Index k = 0; k < nf; ++k) dx[free[k]] = step[k];
  return dx;
}

}  // namespace

LeastSquaresResult solveConstrainedLeastSquares(const LeastSquaresProblem& problem, const VectorXd& x0,
                                                const IkSettings& settings) {
  const Index n = problem.variables;
  if (x0.size() != n || problem.lower.size() != n || problem.upper.size() != n)
    throw NumericError("solveConstrainedLeastSquares: x0 / bounds must have " + std::to_string(n) + " entries");
  if (!problem.evaluate) throw NumericError("solveConstrainedLeastSquares: no evaluate callback");
  for (Index i = 0; i < n; ++i)
    if (!(problem.lower[i] <= problem.upper[i]))
      throw NumericError("solveConstrainedLeastSquares: lower > upper for variable " + std::to_string(i));

  auto evaluate = [&](const VectorXd& x, Evaluation& e) {
    e.rh.resize(problem.hard_rows);
    e.rs.resize(problem.soft_rows);
    e.Jh.resize(problem.hard_rows, n);
    e.Js.resize(problem.soft_rows, n);
    problem.evaluate(x, e.rh, e.Jh, e.rs, e.Js);
    e.theta = e.rh.norm();
    e.soft = 0.5 * e.rs.squaredNorm();
    return allFinite(e.rh) && allFinite(e.rs) && e.Jh.allFinite() && e.Js.allFinite();
  };
  auto hardInf = [](const Evaluation& e) { return e.rh.size() ? e.rh.cwiseAbs().maxCoeff() : 0.0; };

  LeastSquaresResult result;
  VectorXd x = x0.cwiseMax(problem.lower).cwiseMin(problem.upper);
  Evaluation cur, trial;
  auto finish = [&](IkStatus status, int iterations) {
    result.status = status;
    result.x = x;
    result.iterations = iterations;
    result.hard_residual = hardInf(cur);
    result.soft_cost = cur.soft;
    return result;
  };
  if (!evaluate(x, cur)) return finish(IkStatus::NumericalFailure, 0);

  double soft_damping = 1e-8;  // relative; raised when full soft steps are rejected, lowered when accepted
  double rho = 1.0;  // exact-penalty weight, raised when needed so the step descends the merit
  const double bound_eps = 1e-12;
  std::vector<Index> free;
  std::vector<char> fixed(static_cast<size_t>(n));
  for (int it = 0; it < settings.max_iterations; ++it) {
    // Far from the hard manifold, only the hard residual is reduced (pure LM): the soft step lives
    // in the linearized null space and only makes sense close to the manifold.
    const bool with_soft = cur.theta <= settings.soft_activation;
    // Active set: freeze variables at a bound that the step would push outwards, recompute.
    std::fill(fixed.begin(), fixed.end(), 0);
    VectorXd dx;
    for (Index pass = 0; pass <= n; ++pass) {
      free.clear();
      for (Index i = 0; i < n; ++i)
        if (!fixed[static_cast<size_t>(i)]) free.push_back(i);
      dx = computeStep(cur, free, settings, with_soft, soft_damping);
      bool changed = false;
      for (Index i : free) {
        const bool at_lower = x[i] <= problem.lower[i] + bound_eps && dx[i] < 0.0;
        const bool at_upper = x[i] >= problem.upper[i] - bound_eps && dx[i] > 0.0;
        if (at_lower || at_upper) fixed[static_cast<size_t>(i)] = changed = true;
      }
      if (!changed) break;
    }
    const double step_inf = dx.size() ? dx.cwiseAbs().maxCoeff() : 0.0;
    if (!std::isfinite(step_inf)) return finish(IkStatus::NumericalFailure, it);
    if (hardInf(cur) <= settings.hard_tolerance && step_inf <= settings.step_tolerance)
      return finish(IkStatus::Converged, it);
    if (step_inf > settings.max_step) dx *= settings.max_step / step_inf;

    // Directional derivative of the merit rho |r_h| + 1/2 |r_s|^2 along dx.
    const double d_soft = cur.rs.size() ? cur.rs.dot(cur.Js * dx) : 0.0;
    double d_hard = 0.0;
    if (cur.theta > 0.0) d_hard = cur.rh.dot(cur.Jh * dx) / cur.theta;
    if (d_hard < 0.0 && d_soft > 0.0) rho = std::max(rho, 2.0 * d_soft / -d_hard);
    const double slope = rho * d_hard + d_soft;
    const double merit = rho * cur.theta + cur.soft;

    double alpha = 1.0;
    bool accepted = false;
    VectorXd xt;
    for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
      xt = (x + alpha * dx).cwiseMax(problem.lower).cwiseMin(problem.upper);
      if (!evaluate(xt, trial)) continue;
      const double mt = rho * trial.theta + trial.soft;
      if (mt <= merit + 1e-4 * alpha * std::min(slope, 0.0) || mt < merit * (1.0 - 1e-14)) {
        accepted = true;
        break;
      }
      if (ls == 0 && with_soft && cur.rh.size() > 0) {
        // Second-order correction: the full step left the curved hard manifold; pull back onto it
        // with a minimum-norm step using the current Jacobian (avoids the Maratos effect).
        MatrixXd A = cur.Jh * cur.Jh.transpose();
        A.diagonal().array() += settings.min_damping + settings.damping * cur.theta * cur.theta;
        const VectorXd xc = (xt - cur.Jh.transpose() * A.ldlt().solve(trial.rh))
                                .cwiseMax(problem.lower).cwiseMin(problem.upper);
        Evaluation corrected;
        if (evaluate(xc, corrected) && rho * corrected.theta + corrected.soft <= merit + 1e-4 * std::min(slope, 0.0)) {
          xt = xc;
          std::swap(trial, corrected);
          accepted = true;
          break;
        }
      }
    }
    // Stationary hard residual (unreachable target): |J_h^T r_h| ~ 0 while |r_h| is not.
    const auto stalled = [&]() {
      if (hardInf(cur) <= settings.hard_tolerance) return false;
      VectorXd g = cur.Jh.transpose() * cur.rh;
      for (Index i = 0; i < n; ++i)
        if (fixed[static_cast<size_t>(i)]) g[i] = 0.0;
      return g.norm() <= settings.stationarity_tolerance * cur.theta;
    };
    if (!accepted) {
      if (hardInf(cur) <= settings.hard_tolerance) return finish(IkStatus::Converged, it);
      return finish(stalled() ? IkStatus::Infeasible : IkStatus::NumericalFailure, it);
    }
    if (with_soft) soft_damping = alpha == 1.0 ? std::max(1e-8, soft_damping / 4) : std::min(1e4, soft_damping * 8);
    const double previous_theta = cur.theta;
    x = xt;
    std::swap(cur, trial);
    // Only a rounding-level move was possible: the soft cost is stationary on the manifold.
    if (hardInf(cur) <= settings.hard_tolerance && alpha * step_inf <= settings.step_tolerance)
      return finish(IkStatus::Converged, it + 1);
    // A hard residual that no longer decreases at a stationary point will not reach zero.
    if (cur.theta > 0.0 && previous_theta - cur.theta <= 1e-9 * previous_theta && stalled())
      return finish(IkStatus::Infeasible, it + 1);
  }
  return finish(IkStatus::MaxIterations, settings.max_iterations);
}

}  // namespace contacto
