#pragma once
// FED-compatible force parametrization (paper Sec. III, eqs. (8)-(11)).
//
// Newton-Euler for a robot whose root body f is fixed, moments about the fixed world origin O
// (eq. (8)):   d_f = J_ff^T f_f + J_fj(q)^T f_j,   J^T of one point at p = A(p) = [I_3; [p]_x].
// J_ff^T (6 x 3k_f) is constant because the root points do not move. Column-pivoting QR
// J_ff^T [Pi_1 Pi_2] = Q [R_1 R_2] (R_1 6x6 upper triangular, invertible iff the root points are
// not collinear) gives every solution of eq. (8) as (eq. (11))
//
//     f = Y d_f + Z(q) f~,     f~ = [f_2; f_j]  (dimension 3k - 6),
//     Y = [Pi_1 R_1^{-1} Q^T; 0],
//     Z = [Pi_2 - Pi_1 R_1^{-1} R_2,  -Pi_1 R_1^{-1} Q^T J_fj(q)^T;  0,  I].
//
// NOTE: the paper's eq. (11) prints the upper-right block as -Pi_1 R_1^{-1} J_fj^T; the Q^T
// factor is missing there (a typo: eq. (10) has R_1^{-1} Q^T (d_f - J_fj^T f_j)). Without it
// Newton-Euler does not hold; the tests check the residual.
//
// Write Yf = Pi_1 R_1^{-1} Q^T (3k_f x 6) and N = Pi_2 - Pi_1 R_1^{-1} R_2 (3k_f x (3k_f - 6)),
// both constant (computed once here). The root forces are then
//     f_f = Yf (d_f - J_fj^T f_j) + N f_2,    the moving forces f_j are f~'s tail,
// so evaluating f costs one 6-vector wrench of the moving forces and a 3k_f x 3k_f product: no Z
// is formed and nothing is allocated. Everything is templated on the scalar (double, Jet<K>).
#include <Eigen/Core>
#include <Eigen/QR>

#include "contacto/core/error.hpp"

namespace contacto {

/// Constant part of the FED-compatible parametrization for one fixed root and contact set.
class FedParametrization {
 public:
  /// rootPointsWorld: world positions of the root body's points (3 x k_f, fixed); movingPointCount:
  /// k_j, the number of points on other bodies. Throws InputError if the root points are fewer than
  /// 3 or collinear (rank of J_ff^T < 6), NumericError if a position is not finite.
  FedParametrization(const Eigen::Matrix3Xd& rootPointsWorld, Eigen::Index movingPointCount);

  Eigen::Index rootPointCount() const { return root_point_count_; }              ///< k_f
  Eigen::Index movingPointCount() const { return moving_point_count_; }            ///< k_j
  Eigen::Index pointCount() const { return root_point_count_ + moving_point_count_; }            ///< k
  Eigen::Index forceDimension() const { return 3 * (root_point_count_ + moving_point_count_); }  ///< dim f = 3k
  Eigen::Index reducedDimension() const { return 3 * (root_point_count_ + moving_point_count_) - 6; }  ///< dim f~ = 3k - 6

  const Eigen::Matrix3Xd& rootPoints() const { return root_points_; }
  /// Yf = Pi_1 R_1^{-1} Q^T (3k_f x 6): f_f's dependence on d_f.
  const Eigen::MatrixXd& rootParticular() const { return root_particular_; }
  /// N = Pi_2 - Pi_1 R_1^{-1} R_2 (3k_f x (3k_f - 6)): constant upper-left block of Z.
  const Eigen::MatrixXd& rootNullBlock() const { return root_null_; }
  /// Column permutation [Pi_1 Pi_2] of the QR.
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic>& permutation() const { return permutation_; }
  /// Full Y = [Yf; 0] (3k x 6).
  Eigen::MatrixXd Y() const;

  /// f = Y d_f + Z(q) f~ (eq. (11)). d: 6 (wrench [F; M_O]), moving_points: 3 x k_j world positions
  /// of the moving points (in parametrization order), ftilde: 3k - 6, f: 3k output (resized by the
  /// caller). All of the same scalar (double or Jet<K>). No allocation.
  template <class DD, class DP, class DT, class DF>
  void forces(const Eigen::MatrixBase<DD>& d, const Eigen::MatrixBase<DP>& moving_points,
              const Eigen::MatrixBase<DT>& ftilde, const Eigen::MatrixBase<DF>& f) const;

  /// Y d_f (3k): the particular solution; f = Y d_f + Z f~ is affine in f~ with this offset.
  template <class DD, class DF>
  void particularForces(const Eigen::MatrixBase<DD>& d, const Eigen::MatrixBase<DF>& f) const;

  /// Upper-right block X(q) = -Yf J_fj(q)^T of Z (3k_f x 3k_j). Linear in the positions: on jet
  /// positions the entries' Taylor coefficients are those of X(q(t)).
  template <class DP, class DX>
  void movingBlock(const Eigen::MatrixBase<DP>& moving_points, const Eigen::MatrixBase<DX>& X) const;

  /// Full Z(q) = df/df~ (3k x (3k - 6)), dense: [N, X(q); 0, I].
  template <class DP, class DZ>
  void nullSpaceMatrix(const Eigen::MatrixBase<DP>& moving_points, const Eigen::MatrixBase<DZ>& Z) const;

  /// f~ = [Pi_2^T f_f; f_j] from a force vector f (3k). If f satisfies Newton-Euler for some d_f,
  /// forces(d_f, points, reduce(f)) == f: the parametrization is surjective.
  Eigen::VectorXd reduce(const Eigen::VectorXd& f) const;

 private:
  Eigen::Index root_point_count_ = 0, moving_point_count_ = 0;  // k_f, k_j
  Eigen::Matrix3Xd root_points_;
  Eigen::MatrixXd root_particular_;  // Yf
  Eigen::MatrixXd root_null_;        // N
  // [Yf N] row-major: f_f = W [d - J_fj^T f_j; f_2], one pass over contiguous rows.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> root_map_;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic> permutation_;
};

// ---------------------------------------------------------------------------------------------
// Templated evaluation. Scalars only need +, -, * with double and with themselves.

template <class DD, class DP, class DT, class DF>
void FedParametrization::forces(const Eigen::MatrixBase<DD>& d, const Eigen::MatrixBase<DP>& moving_points,
                                const Eigen::MatrixBase<DT>& ftilde, const Eigen::MatrixBase<DF>& fOut) const {
  using S = typename DT::Scalar;
  auto& f = const_cast<Eigen::MatrixBase<DF>&>(fOut).derived();
  eigen_assert(d.size() == 6 && moving_points.cols() == moving_point_count_ && ftilde.size() == reducedDimension() &&
               f.size() == forceDimension());
  const Eigen::Index root_free_dimension = 3 * root_point_count_ - 6;  // dim f_2: f~'s root part
  // r = d_f - J_fj^T f_j = d_f - sum_j [f_j; p_j x f_j]  (right-hand side of eq. (10))
  S r[6] = {d(0), d(1), d(2), d(3), d(4), d(5)};
  for (Eigen::Index j = 0; j < moving_point_count_; ++j) {
    const S& fx = ftilde(root_free_dimension + 3 * j);
    const S& fy = ftilde(root_free_dimension + 3 * j + 1);
    const S& fz = ftilde(root_free_dimension + 3 * j + 2);
    const S& px = moving_points(0, j);
    const S& py = moving_points(1, j);
    const S& pz = moving_points(2, j);
    r[0] -= fx;
    r[1] -= fy;
    r[2] -= fz;
    r[3] -= py * fz - pz * fy;
    r[4] -= pz * fx - px * fz;
    r[5] -= px * fy - py * fx;
  }
  // f_f = Yf r + N f_2
  for (Eigen::Index i = 0; i < 3 * root_point_count_; ++i) {
    const double* w = root_map_.data() + i * root_map_.cols();
    S acc = r[0] * w[0];
    for (int c = 1; c < 6; ++c) acc += r[c] * w[c];
    for (Eigen::Index m = 0; m < root_free_dimension; ++m) acc += ftilde(m) * w[6 + m];
    f(i) = acc;
  }
  // f_j = f~'s tail (identity block of Z)
  for (Eigen::Index m = 0; m < 3 * moving_point_count_; ++m) f(3 * root_point_count_ + m) = ftilde(root_free_dimension + m);
}

template <class DD, class DF>
void FedParametrization::particularForces(const Eigen::MatrixBase<DD>& d, const Eigen::MatrixBase<DF>& fOut) const {
  using S = typename DD::Scalar;
  auto& f = const_cast<Eigen::MatrixBase<DF>&>(fOut).derived();
  eigen_assert(d.size() == 6 && f.size() == forceDimension());
  for (Eigen::Index i = 0; i < 3 * root_point_count_; ++i) {
    const double* w = root_map_.data() + i * root_map_.cols();
    S acc = d(0) * w[0];
    for (int c = 1; c < 6; ++c) acc += d(c) * w[c];
    f(i) = acc;
  }
  for (Eigen::Index m = 0; m < 3 * moving_point_count_; ++m) f(3 * root_point_count_ + m) = S(0.0);
}

template <class DP, class DX>
void FedParametrization::movingBlock(const Eigen::MatrixBase<DP>& moving_points, const Eigen::MatrixBase<DX>& XOut) const {
  using S = typename DP::Scalar;
  auto& X = const_cast<Eigen::MatrixBase<DX>&>(XOut).derived();
  eigen_assert(moving_points.cols() == moving_point_count_ && X.rows() == 3 * root_point_count_ && X.cols() == 3 * moving_point_count_);
  const Eigen::MatrixXd& Yf = root_particular_;
  for (Eigen::Index j = 0; j < moving_point_count_; ++j) {
    const S& px = moving_points(0, j);
    const S& py = moving_points(1, j);
    const S& pz = moving_points(2, j);
    // column a of A(p) = [e_a; p x e_a]; X(:, 3j + a) = -Yf A(p)(:, a)
    for (Eigen::Index i = 0; i < 3 * root_point_count_; ++i) {
      X(i, 3 * j + 0) = py * Yf(i, 5) - pz * Yf(i, 4) - S(Yf(i, 0));  // p x e_x = (0, pz, -py)
      X(i, 3 * j + 1) = pz * Yf(i, 3) - px * Yf(i, 5) - S(Yf(i, 1));  // p x e_y = (-pz, 0, px)
      X(i, 3 * j + 2) = px * Yf(i, 4) - py * Yf(i, 3) - S(Yf(i, 2));  // p x e_z = (py, -px, 0)
    }
  }
}

template <class DP, class DZ>
void FedParametrization::nullSpaceMatrix(const Eigen::MatrixBase<DP>& moving_points,
                                         const Eigen::MatrixBase<DZ>& ZOut) const {
  using S = typename DP::Scalar;
  auto& Z = const_cast<Eigen::MatrixBase<DZ>&>(ZOut).derived();
  eigen_assert(Z.rows() == forceDimension() && Z.cols() == reducedDimension());
  const Eigen::Index root_free_dimension = 3 * root_point_count_ - 6;
  for (Eigen::Index c = 0; c < Z.cols(); ++c)
    for (Eigen::Index i = 0; i < Z.rows(); ++i) Z(i, c) = S(0.0);
  for (Eigen::Index c = 0; c < root_free_dimension; ++c)
    for (Eigen::Index i = 0; i < 3 * root_point_count_; ++i) Z(i, c) = S(root_null_(i, c));
  movingBlock(moving_points, Z.block(0, root_free_dimension, 3 * root_point_count_, 3 * moving_point_count_));
  for (Eigen::Index m = 0; m < 3 * moving_point_count_; ++m) Z(3 * root_point_count_ + m, root_free_dimension + m) = S(1.0);
}

}  // namespace contacto
