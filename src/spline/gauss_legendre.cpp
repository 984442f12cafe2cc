#include "contacto/spline/gauss_legendre.hpp"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "contacto/core/error.hpp"

namespace contacto {

void gaussLegendre(int g, Eigen::VectorXd& nodes, Eigen::VectorXd& weights) {
  if (g < 1) throw InputError("gaussLegendre: expected at least 1 node, got " + std::to_string(g));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(g, g);
  for (int k = 1; k < g; ++k) {
    const double beta = k / std::sqrt(4.0 * k * k - 1.0);
    J(k, k - 1) = J(k - 1, k) = beta;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(J);
  nodes = es.eigenvalues();
  weights = 2.0 * es.eigenvectors().row(0).transpose().array().square();
}

}  // namespace contacto
