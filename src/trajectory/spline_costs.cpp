#include "contacto/trajectory/spline_costs.hpp"

#include <cmath>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/spline/gram.hpp"

namespace contacto {

namespace {
void checkWeights(const BSpline& q, const Eigen::VectorXd& w, const char* where) {
  if (w.size() != q.dimension())
    throw InputError(std::string(where) + ": " + std::to_string(w.size()) + " weights for a spline of dimension " +
                     std::to_string(q.dimension()));
  for (Eigen::Index i = 0; i < w.size(); ++i)
    if (!(w[i] >= 0.0) || !std::isfinite(w[i]))
      throw InputError(std::string(where) + ": weight " + std::to_string(i) + " = " + std::to_string(w[i]) +
                       ", expected finite >= 0");
}
}  // namespace

SplineQuadraticCost SplineQuadraticCost::jerk(const BSpline& q, const Eigen::VectorXd& weights) {
  checkWeights(q, weights, "SplineQuadraticCost::jerk");
  SplineQuadraticCost c;
  c.exponent_ = -5;
  c.weights_ = weights;
  c.G_ = derivativeGramMatrix(q, 3);
  return c;
}

SplineQuadraticCost SplineQuadraticCost::reference(const BSpline& q, const BSpline& reference,
                                                   const Eigen::VectorXd& weights) {
  checkWeights(q, weights, "SplineQuadraticCost::reference");
  if (reference.dimension() != q.dimension())
    throw InputError("SplineQuadraticCost::reference: reference of dimension " + std::to_string(reference.dimension()) +
                     ", expected " + std::to_string(q.dimension()));
  SplineQuadraticCost c;
  c.exponent_ = 1;
  c.weights_ = weights;
  c.G_ = derivativeGramMatrix(q, 0);
  c.C_ = crossGramMatrix(q, reference, 0);
  c.R_ = reference.controlPoints();
  const Eigen::MatrixXd Gr = derivativeGramMatrix(reference, 0);
  c.reference_term_ = (weights.asDiagonal() * c.R_ * Gr * c.R_.transpose()).trace();
  return c;
}

void SplineQuadraticCost::checkP(const Eigen::MatrixXd& P, double T) const {
  if (P.rows() != nq() || P.cols() != controlPoints())
    throw NumericError("SplineQuadraticCost: control points " + std::to_string(P.rows()) + " x " +
                       std::to_string(P.cols()) + ", expected " + std::to_string(nq()) + " x " +
                       std::to_string(controlPoints()));
  if (!(T > 0.0) || !std::isfinite(T)) throw NumericError("SplineQuadraticCost: duration must be finite > 0");
}

// The products into scratch sized once (no allocation in the NLP callbacks that call value and
// gradient every iteration), in the order the former temporaries had: the same GEMM calls on the
// same shapes, so the same values bit for bit.
void SplineQuadraticCost::sizeScratch(const Eigen::MatrixXd& P) const {
  wp_.resize(P.rows(), P.cols());
  pg_.resize(P.rows(), G_.cols());
  if (R_.size() > 0) {
    pc_.resize(P.rows(), C_.cols());
    rc_.resize(R_.rows(), C_.rows());
  }
}

double SplineQuadraticCost::bracket(const Eigen::MatrixXd& P) const {
  sizeScratch(P);
  wp_ = weights_.asDiagonal() * P;
  pg_.noalias() = wp_ * G_;
  double b = (pg_ * P.transpose()).trace();
  if (R_.size() > 0) {
    pc_.noalias() = wp_ * C_;
    b += -2.0 * (pc_ * R_.transpose()).trace() + reference_term_;
  }
  return b;
}

const Eigen::MatrixXd& SplineQuadraticCost::bracketGradient(const Eigen::MatrixXd& P) const {
  sizeScratch(P);
  pg_.noalias() = P * G_;
  if (R_.size() > 0) {
    rc_.noalias() = R_ * C_.transpose();
    pg_ -= rc_;
  }
  wp_ = 2.0 * (weights_.asDiagonal() * pg_);
  return wp_;
}

double SplineQuadraticCost::value(const Eigen::MatrixXd& P, double T) const {
  checkP(P, T);
  return std::pow(T, exponent_) * bracket(P);
}

void SplineQuadraticCost::gradient(const Eigen::MatrixXd& P, double T, Eigen::MatrixXd& dP, double& dT) const {
  checkP(P, T);
  const double Te = std::pow(T, exponent_);
  dP = Te * bracketGradient(P);  // before bracket(P): both use the scratch
  dT = exponent_ * std::pow(T, exponent_ - 1) * bracket(P);
}

Eigen::MatrixXd SplineQuadraticCost::hessian(const Eigen::MatrixXd& P, double T) const {
  checkP(P, T);
  const int n = controlPoints(), d = nq();
  const Eigen::Index N = static_cast<Eigen::Index>(n) * d;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(N + 1, N + 1);
  const double Te = std::pow(T, exponent_);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int c = 0; c < d; ++c) H(i * d + c, j * d + c) = 2.0 * Te * weights_[c] * G_(i, j);
  const Eigen::MatrixXd g = exponent_ * std::pow(T, exponent_ - 1) * bracketGradient(P);  // d^2 c / dP dT
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < d; ++c) H(i * d + c, N) = H(N, i * d + c) = g(c, i);
  H(N, N) = exponent_ * (exponent_ - 1) * std::pow(T, exponent_ - 2) * bracket(P);
  return H;
}

}  // namespace contacto
