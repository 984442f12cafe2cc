#pragma once
/// \file
/// The exact quadratic cost terms of a joint trajectory (TRAJECTORY.md, "Cost"), for a joint spline
/// Q(s) in normalized time s = t / T with control points P (nq x n), per-joint weights W = diag(w):
///
///   jerk:       integral_0^T |W^(1/2) q'''(t)|^2 dt      = T^-5 tr(W P G_3 P^T)
///   reference:  integral_0^T |W^(1/2) (q - q_ref)(t)|^2 dt = T tr(W (P G_0 P^T - 2 P C R^T + R G_r R^T))
///
/// (q''' = Q_sss / T^3, dt = T ds; the reference q_ref(t) = R(t / T) is a spline in normalized time
/// too, on its own knots: C is the cross Gram matrix). Both are exact (Gram matrices), with exact
/// gradients and Hessians in (P, T).
#include <Eigen/Core>

#include "contacto/spline/bspline.hpp"

namespace contacto {

/// c(P, T) = T^e tr(W (P G P^T - 2 P C R^T + R G_r R^T)): jerk (e = -5, no reference) or
/// reference (e = 1). Variables ordered x = [vec(P) (column-major: control point i, joint c at
/// i * nq + c); T]. value / gradient work in member scratch (no allocation per call, for the NLP
/// callbacks): one object is not for concurrent calls (each NLP term holds its own).
class SplineQuadraticCost {
 public:
  /// integral of the weighted squared third derivative (degree >= 3 for a nonzero cost).
  static SplineQuadraticCost jerk(const BSpline& q, const Eigen::VectorXd& weights);
  /// integral of the weighted squared distance to `reference` (same dimension and [0, 1] interval).
  static SplineQuadraticCost reference(const BSpline& q, const BSpline& reference, const Eigen::VectorXd& weights);

  int nq() const { return static_cast<int>(weights_.size()); }
  int controlPoints() const { return static_cast<int>(G_.rows()); }

  double value(const Eigen::MatrixXd& P, double T) const;
  /// dc/dP (nq x n) and dc/dT.
  void gradient(const Eigen::MatrixXd& P, double T, Eigen::MatrixXd& dP, double& dT) const;
  /// Dense Hessian in x = [vec(P); T] ((nq n + 1) square). The P-P block is 2 T^e (G kron W).
  Eigen::MatrixXd hessian(const Eigen::MatrixXd& P, double T) const;
  /// The Gram matrix G (n x n) of the P-P block: d^2 c / dP_{i,c} dP_{j,c} = 2 T^e w_c G(i, j).
  const Eigen::MatrixXd& gram() const { return G_; }
  int exponent() const { return exponent_; }

 private:
  SplineQuadraticCost() = default;
  /// tr(W (P G P^T - 2 P C R^T + R G_r R^T)) and its gradient 2 W (P G - R C^T).
  double bracket(const Eigen::MatrixXd& P) const;
  /// In scratch (valid until the next bracket / bracketGradient call).
  const Eigen::MatrixXd& bracketGradient(const Eigen::MatrixXd& P) const;
  void checkP(const Eigen::MatrixXd& P, double T) const;
  void sizeScratch(const Eigen::MatrixXd& P) const;

  int exponent_ = 1;
  Eigen::VectorXd weights_;
  Eigen::MatrixXd G_, C_;      // n x n, n x n_ref
  Eigen::MatrixXd R_;          // nq x n_ref (empty for the jerk)
  double reference_term_ = 0.0;  // tr(W R G_r R^T)
  mutable Eigen::MatrixXd wp_, pg_, pc_, rc_;  // scratch: W P (or the gradient), P G, W P C, R C^T
};

}  // namespace contacto
