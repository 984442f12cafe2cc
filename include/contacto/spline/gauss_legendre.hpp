#pragma once
/// \file
/// Gauss–Legendre quadrature: g nodes and weights on [-1, 1], exact for polynomials of degree
/// <= 2g - 1 (B-spline Gram matrices, integrals of polynomial pieces such as the trajectory costs).
#include <Eigen/Core>

namespace contacto {

/// Nodes (increasing) and weights of the g-point rule on [-1, 1] (Golub–Welsch: eigen-decomposition
/// of the Jacobi matrix of the Legendre polynomials). g >= 1 (InputError otherwise). Allocates.
void gaussLegendre(int g, Eigen::VectorXd& nodes, Eigen::VectorXd& weights);

}  // namespace contacto
