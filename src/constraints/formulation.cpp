#include "contacto/constraints/formulation.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "contacto/constraints/continuous_critical.hpp"
#include "contacto/constraints/continuous_min.hpp"
#include "contacto/constraints/hull.hpp"
#include "contacto/constraints/sampled.hpp"
#include "contacto/core/error.hpp"
#include "contacto/core/finite.hpp"
#include "contacto/poly/checks.hpp"
#include "contacto/poly/polynomial.hpp"

namespace contacto {

std::string toString(ConstraintFormulation formulation) {
  switch (formulation) {
    case ConstraintFormulation::ContinuousMin: return "continuous-min";
    case ConstraintFormulation::ContinuousCritical: return "continuous-critical";
    case ConstraintFormulation::Sampled: return "sampled";
    case ConstraintFormulation::Hull: return "hull";
  }
  return "unknown";
}

ConstraintFormulation parseFormulation(std::string_view name) {
  for (const auto f : {ConstraintFormulation::ContinuousMin, ConstraintFormulation::ContinuousCritical,
                       ConstraintFormulation::Sampled, ConstraintFormulation::Hull})
    if (name == toString(f)) return f;
  throw InputError("constraint formulation '" + std::string(name) +
                   "': expected one of continuous-min, continuous-critical, sampled, hull");
}

}  // namespace contacto

namespace contacto::constraints {

IntervalFormulation::IntervalFormulation(int order) : order_(order) {
  if (order < 1 || order > poly::kMaxDegree)
    throw InputError("constraint formulation: Taylor order K = " + std::to_string(order) + " outside [1, " +
                     std::to_string(poly::kMaxDegree) + "]");
}

IntervalWeights IntervalFormulation::makeWeights() const {
  IntervalWeights w;
  const int nc = constraintsPerInterval();
  w.value = Eigen::MatrixXd::Zero(nc, order_ + 1);
  w.gradient = Eigen::MatrixXd::Zero(nc, order_ + 1);
  w.points = Eigen::VectorXd::Constant(nc, std::numeric_limits<double>::quiet_NaN());
  w.slope = Eigen::MatrixXd::Zero(nc, order_ + 1);
  w.curvature = Eigen::VectorXd::Zero(nc);
  return w;
}

void IntervalFormulation::check(double a, double b, std::span<const double> coef, std::size_t values,
                                const IntervalWeights& w) const {
  const int nc = constraintsPerInterval();
  if (w.value.rows() != nc || w.value.cols() != order_ + 1 || w.gradient.rows() != nc ||
      w.gradient.cols() != order_ + 1 || w.points.size() != nc || w.slope.rows() != nc ||
      w.slope.cols() != order_ + 1 || w.curvature.size() != nc)
    throw NumericError("constraints::" + toString(kind()) + ": weights workspace is " +
                       std::to_string(w.value.rows()) + " x " + std::to_string(w.value.cols()) + ", expected " +
                       std::to_string(nc) + " x " + std::to_string(order_ + 1) +
                       " (create it with this formulation's makeWeights())");
  if (coef.size() != static_cast<std::size_t>(order_ + 1))
    throw NumericError("constraints::" + toString(kind()) + ": " + std::to_string(coef.size()) +
                       " Taylor coefficients given, expected K + 1 = " + std::to_string(order_ + 1));
  if (values < static_cast<std::size_t>(constraintsPerInterval()))
    throw NumericError("constraints::" + toString(kind()) + ": values buffer holds " +
                       std::to_string(values) + " entries, need " + std::to_string(constraintsPerInterval()));
  poly::requireCoefficients(coef, "constraints: Taylor coefficients of g");
  poly::requireInterval(a, b, "constraints: interval in tau");
}

void IntervalFormulation::evaluateValues(double a, double b, std::span<const double> coef, std::span<double> values,
                                         IntervalWeights& w) const {
  check(a, b, coef, values.size(), w);
  computeWeights(a, b, coef, w);
  const Eigen::Map<const Eigen::VectorXd> c(coef.data(), order_ + 1);
  for (int r = 0; r < constraintsPerInterval(); ++r) values[r] = w.value.row(r).dot(c);
}

void IntervalFormulation::evaluate(double a, double b, std::span<const double> coef,
                                   const Eigen::Ref<const Eigen::MatrixXd>& dcoef, std::span<double> values,
                                   std::span<double> jacobian, IntervalWeights& w) const {
  check(a, b, coef, values.size(), w);
  const int nc = constraintsPerInterval();
  const Eigen::Index m = dcoef.cols();
  if (dcoef.rows() != order_ + 1)
    throw NumericError("constraints::" + toString(kind()) + ": coefficient Jacobian has " +
                       std::to_string(dcoef.rows()) + " rows, expected K + 1 = " + std::to_string(order_ + 1));
  if (jacobian.size() < static_cast<std::size_t>(nc * m))
    throw NumericError("constraints::" + toString(kind()) + ": Jacobian buffer holds " +
                       std::to_string(jacobian.size()) + " entries, need " + std::to_string(nc * m));
  computeWeights(a, b, coef, w);
  const Eigen::Map<const Eigen::VectorXd> c(coef.data(), order_ + 1);
  for (int r = 0; r < nc; ++r) values[r] = w.value.row(r).dot(c);
  // J = G dcoef, row-major into the caller's buffer. One row (continuous-min): plain dot products
  // over the contiguous columns of dcoef; several rows: Eigen's small-product kernel.
  double probe = 0.0;  // s - s is 0 for finite s and NaN for NaN/Inf
  if (nc == 1) {
    const double* g = w.gradient.data();
    const Eigen::Index ldD = dcoef.outerStride();
    const int K1 = order_ + 1;
    for (Eigen::Index k = 0; k < m; ++k) {
      const double* col = dcoef.data() + k * ldD;
      double sum = 0.0;
      for (int j = 0; j < K1; ++j) sum += g[j] * col[j];
      jacobian[k] = sum;
      probe += sum - sum;
    }
  } else {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobian.data(), nc, m);
    J.noalias() = w.gradient * dcoef;
    probe = (J.array() - J.array()).sum();
  }
  // NaN/Inf in dcoef always reach J (0 * NaN and 0 * Inf are NaN), so checking the output is
  // enough; the input is searched only to name the culprit.
  if (probe != 0.0) {
    requireFinite(dcoef, "constraints: Jacobian of the Taylor coefficients");
    throw NumericError("constraints::" + toString(kind()) +
                       ": Jacobian overflowed from finite inputs (coefficient Jacobian too large)");
  }
}

void IntervalFormulation::jacobianStructure(int row_offset, std::span<const int> columns, std::span<int> rows,
                                            std::span<int> cols) const {
  const std::size_t m = columns.size(), nc = static_cast<std::size_t>(constraintsPerInterval());
  if (rows.size() < nc * m || cols.size() < nc * m)
    throw NumericError("constraints::jacobianStructure: buffers hold " + std::to_string(std::min(rows.size(), cols.size())) +
                       " entries, need " + std::to_string(nc * m));
  for (std::size_t r = 0; r < nc; ++r)
    for (std::size_t k = 0; k < m; ++k) {
      rows[r * m + k] = row_offset + static_cast<int>(r);
      cols[r * m + k] = columns[k];
    }
}

void addCriticalPointHessianTerm(const IntervalWeights& w, int r, const Eigen::Ref<const Eigen::MatrixXd>& dcoef,
                                 double scale, Eigen::Ref<Eigen::MatrixXd> hessian,
                                 Eigen::Ref<Eigen::VectorXd> scratch) {
  const Eigen::Index m = dcoef.cols();
  if (r < 0 || r >= w.curvature.size() || dcoef.rows() != w.slope.cols() || hessian.rows() != m ||
      hessian.cols() != m || scratch.size() < m)
    throw NumericError("constraints::addCriticalPointHessianTerm: constraint " + std::to_string(r) + " of " +
                       std::to_string(w.curvature.size()) + ", dcoef " + std::to_string(dcoef.rows()) + " x " +
                       std::to_string(m) + " (expected " + std::to_string(w.slope.cols()) +
                       " rows), hessian " + std::to_string(hessian.rows()) + " x " +
                       std::to_string(hessian.cols()) + ", scratch " + std::to_string(scratch.size()) +
                       " (expected m x m and >= m with m = dcoef's columns)");
  const double curvature = w.curvature[r];
  if (curvature == 0.0) return;
  // v = d g~'(tau_r)/dx = sum_j j tau_r^(j-1) d coef_j/dx; the term is -v v^T / g~''(tau_r).
  auto v = scratch.head(m);
  v.noalias() = dcoef.transpose() * w.slope.row(r).transpose();
  hessian.noalias() -= (scale / curvature) * v * v.transpose();
}

void addCriticalPointHessianTerm(double curvature, const Eigen::Ref<const Eigen::VectorXd>& slope_gradient,
                                 double scale, Eigen::Ref<Eigen::MatrixXd> hessian) {
  const Eigen::Index m = slope_gradient.size();
  if (hessian.rows() != m || hessian.cols() != m)
    throw NumericError("constraints::addCriticalPointHessianTerm: hessian " + std::to_string(hessian.rows()) + " x " +
                       std::to_string(hessian.cols()) + ", expected " + std::to_string(m) + " x " + std::to_string(m));
  if (curvature == 0.0) return;
  hessian.template selfadjointView<Eigen::Lower>().rankUpdate(slope_gradient, -scale / curvature);
}

bool IntervalFormulation::reuseCachedWeights(double a, double b, IntervalWeights& w) const {
  if (w.cache_valid && w.cache_owner == this && w.cached_a == a && w.cached_b == b) return true;
  w.cached_a = a;
  w.cached_b = b;
  w.cache_valid = true;
  w.cache_owner = this;
  return false;
}

IntervalWeights weightsAtPoints(int order, std::span<const double> taus) {
  if (order < 1 || order > poly::kMaxDegree)
    throw InputError("constraints::weightsAtPoints: Taylor order K = " + std::to_string(order) + " outside [1, " +
                     std::to_string(poly::kMaxDegree) + "]");
  const auto rows = static_cast<Eigen::Index>(taus.size());
  IntervalWeights w;
  w.value.resize(rows, order + 1);
  w.points.resize(rows);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double tau = taus[static_cast<std::size_t>(r)];
    if (!std::isfinite(tau))
      throw InputError("constraints::weightsAtPoints: point " + std::to_string(r) + " is not finite");
    w.points[r] = tau;
    double power = 1.0;
    for (int j = 0; j <= order; ++j) {
      w.value(r, j) = power;
      power *= tau;
    }
  }
  w.gradient = w.value;
  w.slope = Eigen::MatrixXd::Zero(rows, order + 1);
  w.curvature = Eigen::VectorXd::Zero(rows);
  return w;
}

std::unique_ptr<IntervalFormulation> makeFormulation(const FormulationSettings& settings) {
  switch (settings.formulation) {
    case ConstraintFormulation::ContinuousMin: return std::make_unique<ContinuousMin>(settings.order);
    case ConstraintFormulation::ContinuousCritical: return std::make_unique<ContinuousCritical>(settings.order);
    case ConstraintFormulation::Sampled: return std::make_unique<Sampled>(settings.order, settings.samples);
    case ConstraintFormulation::Hull: return std::make_unique<Hull>(settings.order);
  }
  throw LogicError("constraints::makeFormulation: unknown formulation");
}

}  // namespace contacto::constraints
