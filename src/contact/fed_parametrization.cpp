#include "contacto/contact/fed_parametrization.hpp"

#include <string>

#include "contacto/core/finite.hpp"

namespace contacto {

FedParametrization::FedParametrization(const Eigen::Matrix3Xd& rootPointsWorld, Eigen::Index movingPointCount)
    : root_point_count_(rootPointsWorld.cols()), moving_point_count_(movingPointCount), root_points_(rootPointsWorld) {
  requireFinite(rootPointsWorld, "FED parametrization: root point positions");
  if (movingPointCount < 0) throw InputError("FED parametrization: negative number of moving points");
  if (root_point_count_ < 3)
    throw InputError("FED parametrization: the root body has " + std::to_string(root_point_count_) +
                     " contact point(s); at least 3 non-collinear points are needed (rank of J_ff^T must be 6)");

  // J_ff^T = [A(p_1) ... A(p_kf)], A(p) = [I_3; [p]_x]  (eq. (8))
  Eigen::MatrixXd JffT = Eigen::MatrixXd::Zero(6, 3 * root_point_count_);
  for (Eigen::Index k = 0; k < root_point_count_; ++k) {
    const Eigen::Vector3d p = rootPointsWorld.col(k);
    JffT.block<3, 3>(0, 3 * k).setIdentity();
    Eigen::Matrix3d px;
    px << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
    JffT.block<3, 3>(3, 3 * k) = px;
  }

  // Column-pivoting QR: J_ff^T [Pi_1 Pi_2] = Q [R_1 R_2]  (eq. (9)). Collinear root points lose
  // the moment about their line: a pivot below 1e-9 of the largest one is treated as zero.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(6, 3 * root_point_count_);
  qr.setThreshold(1e-9);
  qr.compute(JffT);
  if (qr.rank() < 6)
    throw InputError("FED parametrization: the root body's " + std::to_string(root_point_count_) +
                     " contact points are collinear: J_ff^T has rank " + std::to_string(qr.rank()) +
                     " < 6, so the contact forces cannot balance every wrench (need 3 non-collinear points)");

  permutation_ = qr.colsPermutation();
  const Eigen::MatrixXd P = permutation_.toDenseMatrix().cast<double>();
  const Eigen::MatrixXd Pi1 = P.leftCols(6);
  const Eigen::MatrixXd Pi2 = P.rightCols(3 * root_point_count_ - 6);
  const Eigen::MatrixXd R = qr.matrixR().topRows(6).triangularView<Eigen::Upper>();
  const Eigen::Matrix<double, 6, 6> R1 = R.leftCols(6);
  const Eigen::MatrixXd R2 = R.rightCols(3 * root_point_count_ - 6);
  const Eigen::Matrix<double, 6, 6> Q = qr.householderQ();

  // Pi_1 R_1^{-1} by a triangular solve: M^T = R_1^{-T} Pi_1^T.
  const Eigen::MatrixXd M = R1.transpose().triangularView<Eigen::Lower>().solve(Pi1.transpose()).transpose();
  root_particular_ = M * Q.transpose();  // Yf = Pi_1 R_1^{-1} Q^T      (eq. (11), Y)
  root_null_ = Pi2 - M * R2;             // N  = Pi_2 - Pi_1 R_1^{-1} R_2 (eq. (11), Z upper-left)
  root_map_.resize(3 * root_point_count_, 3 * root_point_count_);
  root_map_ << root_particular_, root_null_;
}

Eigen::MatrixXd FedParametrization::Y() const {
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(forceDimension(), 6);
  y.topRows(3 * root_point_count_) = root_particular_;
  return y;
}

Eigen::VectorXd FedParametrization::reduce(const Eigen::VectorXd& f) const {
  if (f.size() != forceDimension())
    throw NumericError("FED parametrization: reduce expects a force vector of size " +
                       std::to_string(forceDimension()) + ", got " + std::to_string(f.size()));
  Eigen::VectorXd ft(reducedDimension());
  const Eigen::VectorXd permuted = permutation_.transpose() * f.head(3 * root_point_count_);  // [Pi_1 Pi_2]^T f_f
  ft.head(3 * root_point_count_ - 6) = permuted.tail(3 * root_point_count_ - 6);                            // f_2 = Pi_2^T f_f
  ft.tail(3 * moving_point_count_) = f.tail(3 * moving_point_count_);
  return ft;
}

}  // namespace contacto
