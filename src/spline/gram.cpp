// Gram matrices of B-spline bases (gram.hpp): Gauss–Legendre on each piece of the union of the
// breakpoints. On a piece both bases are polynomials of degree p_a - r and p_b - r, so
// ceil((p_a + p_b - 2 r + 1) / 2) nodes integrate their products exactly.
#include "contacto/spline/gram.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "contacto/core/error.hpp"
#include "contacto/spline/gauss_legendre.hpp"

namespace contacto {

Eigen::MatrixXd crossGramMatrix(const BSpline& a, const BSpline& b, int derivative) {
  if (derivative < 0)
    throw InputError("crossGramMatrix: derivative = " + std::to_string(derivative) + ", expected >= 0");
  const double scale = std::max({1.0, std::abs(a.t0()), std::abs(a.t1())});
  if (std::abs(a.t0() - b.t0()) > 1e-12 * scale || std::abs(a.t1() - b.t1()) > 1e-12 * scale)
    throw InputError("crossGramMatrix: the splines span different intervals [" + std::to_string(a.t0()) + ", " +
                     std::to_string(a.t1()) + "] and [" + std::to_string(b.t0()) + ", " + std::to_string(b.t1()) + "]");
  const int pa = a.degree(), pb = b.degree();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(a.numControlPoints(), b.numControlPoints());
  if (derivative > pa || derivative > pb) return C;
  const int degree = pa + pb - 2 * derivative;
  const int g = degree / 2 + 1;  // 2g - 1 >= degree
  Eigen::VectorXd x, w;
  gaussLegendre(g, x, w);
  std::vector<double> cuts = a.breakpoints();
  cuts.insert(cuts.end(), b.breakpoints().begin(), b.breakpoints().end());
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> pieces;
  for (double c : cuts)
    if (pieces.empty() || c - pieces.back() > 1e-13 * scale) pieces.push_back(c);
  Eigen::VectorXd Na(pa + 1), Nb(pb + 1);
  for (std::size_t piece = 0; piece + 1 < pieces.size(); ++piece) {
    const double lo = pieces[piece], hi = pieces[piece + 1];
    const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    for (int k = 0; k < g; ++k) {
      const double t = mid + half * x[k];
      int fa = 0, fb = 0;
      a.basisFunctions(t, derivative, fa, Na);
      b.basisFunctions(t, derivative, fb, Nb);
      C.block(fa, fb, pa + 1, pb + 1).noalias() += (w[k] * half) * (Na * Nb.transpose());
    }
  }
  return C;
}

Eigen::MatrixXd derivativeGramMatrix(const BSpline& spline, int derivative) {
  if (derivative < 0)
    throw InputError("derivativeGramMatrix: derivative = " + std::to_string(derivative) + ", expected >= 0");
  Eigen::MatrixXd G = crossGramMatrix(spline, spline, derivative);
  return 0.5 * (G + G.transpose());  // exactly symmetric
}

}  // namespace contacto
