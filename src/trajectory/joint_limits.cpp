#include "contacto/trajectory/joint_limits.hpp"

#include <cmath>
#include <string>

#include "contacto/core/error.hpp"

namespace contacto {

namespace {

void checkJoint(const BSpline& q, const SpanBasis& basis, int joint, const char* where) {
  if (joint < 0 || joint >= q.dimension())
    throw NumericError(std::string(where) + ": joint " + std::to_string(joint) + " out of range");
  if (basis.degree != q.degree() || basis.coefficients.cols() != q.degree() + 1 ||
      basis.coefficients.rows() < q.degree() + 1)
    throw NumericError(std::string(where) + ": basis built for another spline degree");
}

/// Coefficients a_j (j = 0..p) of q_joint on the interval and their Jacobian B(j, k).
void jointCoefficients(const SpanBasis& basis, const BSpline& q, int joint, Eigen::VectorXd& a, Eigen::MatrixXd& J) {
  const int p = q.degree();
  J = basis.coefficients.topRows(p + 1);
  a = J * q.controlPoints().row(joint).segment(basis.first, p + 1).transpose();
}

}  // namespace

void positionLimitPolynomials(const SpanBasis& basis, const BSpline& q, int joint, double lower, double upper,
                              LimitPolynomial& above_lower, LimitPolynomial& below_upper) {
  checkJoint(q, basis, joint, "positionLimitPolynomials");
  Eigen::VectorXd a;
  Eigen::MatrixXd J;
  jointCoefficients(basis, q, joint, a, J);
  above_lower.coefficients = a;
  above_lower.coefficients[0] -= lower;
  above_lower.jacobian = J;
  above_lower.duration_jacobian = Eigen::VectorXd::Zero(a.size());
  below_upper.coefficients = -a;
  below_upper.coefficients[0] += upper;
  below_upper.jacobian = -J;
  below_upper.duration_jacobian = Eigen::VectorXd::Zero(a.size());
}

void velocityLimitPolynomials(const SpanBasis& basis, const BSpline& q, int joint, double velocity_limit,
                              double duration, LimitPolynomial& below_max, LimitPolynomial& above_min) {
  checkJoint(q, basis, joint, "velocityLimitPolynomials");
  if (!(velocity_limit > 0.0) || !std::isfinite(velocity_limit))
    throw NumericError("velocityLimitPolynomials: velocity limit " + std::to_string(velocity_limit) +
                       ", expected finite > 0");
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw NumericError("velocityLimitPolynomials: duration " + std::to_string(duration) + ", expected finite > 0");
  Eigen::VectorXd a;
  Eigen::MatrixXd J;
  jointCoefficients(basis, q, joint, a, J);
  const int p = q.degree();
  const int n = std::max(p, 1);  // degree p - 1 (a constant spline: degree 0 polynomial, zero)
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd Jd = Eigen::MatrixXd::Zero(n, p + 1);
  for (int j = 0; j + 1 <= p; ++j) {
    d[j] = (j + 1) * a[j + 1];
    Jd.row(j) = (j + 1) * J.row(j + 1);
  }
  Eigen::VectorXd dT = Eigen::VectorXd::Zero(n);
  dT[0] = velocity_limit;
  below_max.coefficients = -d;
  below_max.coefficients[0] += velocity_limit * duration;
  below_max.jacobian = -Jd;
  below_max.duration_jacobian = dT;
  above_min.coefficients = d;
  above_min.coefficients[0] += velocity_limit * duration;
  above_min.jacobian = Jd;
  above_min.duration_jacobian = dT;
}

}  // namespace contacto
