#pragma once
// 3-vector / 3x3 helpers written with explicit scalar operations, so that they need only
// Scalar+Scalar, Scalar*Scalar and Scalar*double: the same code serves double and Taylor jets,
// and products with constant double matrices stay Scalar*double (cheap for jets).
#include <cmath>

#include <Eigen/Core>

#include "contacto/model/pose.hpp"
#include "contacto/taylor/jet.hpp"

namespace contacto::detail {

/// sin and cos together (one recurrence for jets).
inline void sinCos(double x, double& s, double& c) {
  s = std::sin(x);
  c = std::cos(x);
}
template <int K, class T>
inline void sinCos(const Jet<K, T>& x, Jet<K, T>& s, Jet<K, T>& c) {
  contacto::sincos(x, s, c);
}

template <class S>
inline Vector3<S> cross(const Vector3<S>& a, const Vector3<S>& b) {
  return Vector3<S>(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}

/// R * v with a constant double vector v.
template <class S>
inline Vector3<S> mulConst(const Matrix3<S>& R, const Eigen::Vector3d& v) {
  Vector3<S> r;
  for (int i = 0; i < 3; ++i) r[i] = R(i, 0) * v[0] + R(i, 1) * v[1] + R(i, 2) * v[2];
  return r;
}

/// R * C with a constant double matrix C.
template <class S>
inline Matrix3<S> mulConst(const Matrix3<S>& R, const Eigen::Matrix3d& C) {
  Matrix3<S> r;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) r(i, j) = R(i, 0) * C(0, j) + R(i, 1) * C(1, j) + R(i, 2) * C(2, j);
  return r;
}

/// C * v with a constant double matrix C.
template <class S>
inline Vector3<S> constMul(const Eigen::Matrix3d& C, const Vector3<S>& v) {
  Vector3<S> r;
  for (int i = 0; i < 3; ++i) r[i] = v[0] * C(i, 0) + v[1] * C(i, 1) + v[2] * C(i, 2);
  return r;
}

/// R * v.
template <class S>
inline Vector3<S> mul(const Matrix3<S>& R, const Vector3<S>& v) {
  Vector3<S> r;
  for (int i = 0; i < 3; ++i) r[i] = R(i, 0) * v[0] + R(i, 1) * v[1] + R(i, 2) * v[2];
  return r;
}

/// R^T * v.
template <class S>
inline Vector3<S> mulTransposed(const Matrix3<S>& R, const Vector3<S>& v) {
  Vector3<S> r;
  for (int i = 0; i < 3; ++i) r[i] = R(0, i) * v[0] + R(1, i) * v[1] + R(2, i) * v[2];
  return r;
}

/// A * B.
template <class S>
inline Matrix3<S> mul(const Matrix3<S>& A, const Matrix3<S>& B) {
  Matrix3<S> r;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) r(i, j) = A(i, 0) * B(0, j) + A(i, 1) * B(1, j) + A(i, 2) * B(2, j);
  return r;
}

template <class S>
inline Vector3<S> scaled(const Vector3<S>& v, const S& s) {
  return Vector3<S>(v[0] * s, v[1] * s, v[2] * s);
}

template <class S>
inline Vector3<S> constScaled(const Eigen::Vector3d& v, const S& s) {
  return Vector3<S>(s * v[0], s * v[1], s * v[2]);
}

template <class S>
inline Vector3<S> zeroVector() {
  return Vector3<S>(S(0.0), S(0.0), S(0.0));
}

template <class S>
inline Matrix3<S> castMatrix(const Eigen::Matrix3d& C) {
  Matrix3<S> r;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) r(i, j) = S(C(i, j));
  return r;
}

template <class S>
inline Vector3<S> castVector(const Eigen::Vector3d& v) {
  return Vector3<S>(S(v[0]), S(v[1]), S(v[2]));
}

/// M * Rot(axis_k, theta) for a coordinate axis k (0: x, 1: y, 2: z), given c = cos, s = sin:
/// only two columns mix (12 multiplications instead of 27).
template <class S>
inline Matrix3<S> mulAxisRotation(const Matrix3<S>& M, int k, const S& c, const S& s) {
  const int i = (k + 1) % 3, j = (k + 2) % 3;  // Rot_k maps e_i -> c e_i + s e_j, e_j -> -s e_i + c e_j
  Matrix3<S> r;
  r.col(k) = M.col(k);
  for (int row = 0; row < 3; ++row) {
    r(row, i) = M(row, i) * c + M(row, j) * s;
    r(row, j) = M(row, j) * c - M(row, i) * s;
  }
  return r;
}

/// Rodrigues rotation about a unit (double) axis: R = I cos + (1 - cos) a a^T + sin [a]_x.
template <class S>
inline Matrix3<S> axisRotation(const Eigen::Vector3d& a, const S& c, const S& s) {
  const S one_c = S(1.0) - c;
  Matrix3<S> R;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) R(i, j) = one_c * (a[i] * a[j]);
  for (int i = 0; i < 3; ++i) R(i, i) = R(i, i) + c;
  R(0, 1) = R(0, 1) - s * a[2];
  R(1, 0) = R(1, 0) + s * a[2];
  R(0, 2) = R(0, 2) + s * a[1];
  R(2, 0) = R(2, 0) - s * a[1];
  R(1, 2) = R(1, 2) - s * a[0];
  R(2, 1) = R(2, 1) + s * a[0];
  return R;
}

}  // namespace contacto::detail
