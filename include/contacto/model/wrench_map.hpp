#pragma once
// Free-flyer rows of J^T for one contact point (eq. (8) of the paper): a force f
// applied at world point p contributes the wrench [f; p x f] about the world origin, i.e.
// A(p) f with A(p) = [I_3; [p]_x] (6x3). Shared by the model and contact layers.
#include <Eigen/Core>

namespace contacto {

/// Skew-symmetric matrix [p]_x with [p]_x v = p x v.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> skew(const Eigen::Matrix<Scalar, 3, 1>& p) {
  Eigen::Matrix<Scalar, 3, 3> S;
  const Scalar zero(0.0);
  S << zero, -p.z(), p.y(),  //
      p.z(), zero, -p.x(),   //
      -p.y(), p.x(), zero;
  return S;
}

/// A(p) = [I_3; [p]_x]: maps a force at world point p to the wrench [F; M_O] about the origin.
template <class Scalar>
Eigen::Matrix<Scalar, 6, 3> wrenchMap(const Eigen::Matrix<Scalar, 3, 1>& p) {
  Eigen::Matrix<Scalar, 6, 3> A;
  const Scalar zero(0.0), one(1.0);
  A << one, zero, zero,  //
      zero, one, zero,   //
      zero, zero, one,   //
      zero, -p.z(), p.y(),  //
      p.z(), zero, -p.x(),  //
      -p.y(), p.x(), zero;
  return A;
}

/// Writes A(p) into a 6x3 block (no allocation; for assembling J_ff^T of several points).
template <class Derived>
void writeWrenchMap(const Eigen::Vector3d& p, Eigen::MatrixBase<Derived> const& block_) {
  auto& block = const_cast<Eigen::MatrixBase<Derived>&>(block_);
  block.template topRows<3>().setIdentity();
  block(3, 0) = 0.0;     block(3, 1) = -p.z();  block(3, 2) = p.y();
  block(4, 0) = p.z();   block(4, 1) = 0.0;     block(4, 2) = -p.x();
  block(5, 0) = -p.y();  block(5, 1) = p.x();   block(5, 2) = 0.0;
}

}  // namespace contacto
