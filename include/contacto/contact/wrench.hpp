#pragma once
// Total wrench of point contact forces about the world origin O: sum_k [f_k; p_k x f_k] = J^T f
// (A(p) = [I_3; [p]_x], eq. (8)). Used to check Newton-Euler (eq. (8)) independently of the
// parametrization.
#include <Eigen/Core>

namespace contacto {

/// sum_k [f_k; p_k x f_k] for points (3 x k, world) and forces f (3k, same order). Templated.
template <class DP, class DF>
Eigen::Matrix<typename DF::Scalar, 6, 1> contactWrench(const Eigen::MatrixBase<DP>& points,
                                                       const Eigen::MatrixBase<DF>& f) {
  using S = typename DF::Scalar;
  eigen_assert(f.size() == 3 * points.cols());
  Eigen::Matrix<S, 6, 1> w;
  for (int c = 0; c < 6; ++c) w(c) = S(0.0);
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    const S& fx = f(3 * k);
    const S& fy = f(3 * k + 1);
    const S& fz = f(3 * k + 2);
    const auto& px = points(0, k);
    const auto& py = points(1, k);
    const auto& pz = points(2, k);
    w(0) += fx;
    w(1) += fy;
    w(2) += fz;
    w(3) += py * fz - pz * fy;
    w(4) += pz * fx - px * fz;
    w(5) += px * fy - py * fx;
  }
  return w;
}

/// Newton-Euler residual contactWrench(points, f) - d (6): zero when f balances the wrench d_f.
template <class DP, class DF, class DD>
Eigen::Matrix<typename DF::Scalar, 6, 1> wrenchResidual(const Eigen::MatrixBase<DP>& points,
                                                        const Eigen::MatrixBase<DF>& f,
                                                        const Eigen::MatrixBase<DD>& d) {
  Eigen::Matrix<typename DF::Scalar, 6, 1> w = contactWrench(points, f);
  for (int c = 0; c < 6; ++c) w(c) -= d(c);
  return w;
}

}  // namespace contacto
