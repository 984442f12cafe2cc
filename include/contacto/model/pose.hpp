#pragma once
// A rigid placement (rotation + translation) on any scalar. Kept as a plain pair instead of
// Eigen::Transform so that the same code runs on double and on Taylor jets (contacto::Jet<K>).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace contacto {

template <class Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <class Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

/// World (or parent) placement of a frame: x_world = rotation * x_local + translation.
template <class Scalar>
struct Pose {
  Matrix3<Scalar> rotation;
  Vector3<Scalar> translation;
};

/// Pose<double> -> Eigen isometry.
inline Eigen::Isometry3d toIsometry(const Pose<double>& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.rotation;
  T.translation() = p.translation;
  return T;
}

/// Eigen isometry -> Pose<double>.
inline Pose<double> toPose(const Eigen::Isometry3d& T) { return {T.linear(), T.translation()}; }

}  // namespace contacto
