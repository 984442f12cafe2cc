// B-spline Gram matrices (gram.hpp) against composite Simpson quadrature of the evaluated splines
// (de Boor evaluation, independent of the basis-function code the Gram matrices use).
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/spline/bspline.hpp"
#include "contacto/spline/gauss_legendre.hpp"
#include "contacto/spline/gram.hpp"

using namespace contacto;

namespace {

/// Composite Simpson on each piece between the given breakpoints (the integrands are smooth there;
/// a derivative of order = degree jumps at knots).
double simpson(const std::function<double(double)>& f, std::vector<double> cuts, int n = 20000) {
  std::sort(cuts.begin(), cuts.end());
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (!(b > a)) continue;
    // One-sided values at the ends: evaluate just inside the piece.
    const double h = (b - a) / n, e = 1e-12 * (b - a);
    double s = f(a + e) + f(b - e);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
    total += s * h / 3.0;
  }
  return total;
}

Eigen::MatrixXd controlPoints(int d, int n, double phase) {
  Eigen::MatrixXd P(d, n);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < n; ++j) P(i, j) = std::sin(1.3 * j + 0.7 * i + phase) + 0.1 * j;
  return P;
}

/// Degree 5, non-uniform interior knots with one double knot, on [0.3, 2.5].
BSpline quintic() {
  const std::vector<double> knots{0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.55, 0.9, 0.9, 1.4, 1.7, 2.2,
                                  2.5, 2.5, 2.5, 2.5, 2.5, 2.5};
  return BSpline(5, knots, controlPoints(2, static_cast<int>(knots.size()) - 6, 0.0));
}

/// Cubic on different (uniform) knots over the same interval.
BSpline cubic() {
  const std::vector<double> knots = BSpline::clampedUniformKnots(3, 9, 0.3, 2.5);
  return BSpline(3, knots, controlPoints(2, 9, 1.1));
}

TEST(GaussLegendre, ExactUpToDegree2gMinus1) {
  for (int g = 1; g <= 8; ++g) {
    Eigen::VectorXd x, w;
    gaussLegendre(g, x, w);
    for (int k = 0; k <= 2 * g - 1; ++k) {
      double s = 0.0;
      for (int i = 0; i < g; ++i) s += w[i] * std::pow(x[i], k);
      EXPECT_NEAR(s, k % 2 ? 0.0 : 2.0 / (k + 1), 1e-14) << "g " << g << " k " << k;
    }
  }
  Eigen::VectorXd x, w;
  EXPECT_THROW(gaussLegendre(0, x, w), InputError);
}

TEST(Gram, QuadraticFormIsTheIntegralOfTheSquaredDerivative) {
  for (const BSpline& s : {quintic(), cubic()}) {
    for (int r = 0; r <= s.degree(); ++r) {
      const Eigen::MatrixXd G = derivativeGramMatrix(s, r);
      const Eigen::MatrixXd& P = s.controlPoints();
      const double exact = (P * G * P.transpose()).trace();
      const double quad = simpson([&](double t) { return s.evaluate(t, r).squaredNorm(); }, s.breakpoints());
      EXPECT_NEAR(exact, quad, 1e-7 * (1 + std::abs(quad))) << "degree " << s.degree() << " r " << r;
      // Symmetric, banded, positive semi-definite.
      EXPECT_EQ((G - G.transpose()).cwiseAbs().maxCoeff(), 0.0);
      for (int i = 0; i < G.rows(); ++i)
        for (int j = 0; j < G.cols(); ++j) {
          if (std::abs(i - j) > s.degree()) {
            EXPECT_EQ(G(i, j), 0.0);
          }
        }
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G).eigenvalues().minCoeff(), -1e-9 * G.norm());
    }
    EXPECT_EQ(derivativeGramMatrix(s, s.degree() + 1).cwiseAbs().maxCoeff(), 0.0);
  }
  // Partition of unity: the 0-th Gram matrix sums to the interval length.
  const BSpline s = quintic();
  EXPECT_NEAR(derivativeGramMatrix(s, 0).sum(), s.t1() - s.t0(), 1e-14);
}

TEST(Gram, CrossGramGivesTheDistanceToAReferenceOnOtherKnots) {
  const BSpline a = quintic(), b = cubic();
  for (int r : {0, 1, 3}) {
    const Eigen::MatrixXd Ga = derivativeGramMatrix(a, r), Gb = derivativeGramMatrix(b, r);
    const Eigen::MatrixXd C = crossGramMatrix(a, b, r);
    ASSERT_EQ(C.rows(), a.numControlPoints());
    ASSERT_EQ(C.cols(), b.numControlPoints());
    const Eigen::MatrixXd &P = a.controlPoints(), &Q = b.controlPoints();
    const double exact = (P * Ga * P.transpose()).trace() - 2 * (P * C * Q.transpose()).trace() +
                         (Q * Gb * Q.transpose()).trace();
    std::vector<double> cuts = a.breakpoints();
    cuts.insert(cuts.end(), b.breakpoints().begin(), b.breakpoints().end());
    const double quad = simpson([&](double t) { return (a.evaluate(t, r) - b.evaluate(t, r)).squaredNorm(); }, cuts);
    EXPECT_NEAR(exact, quad, 1e-7 * (1 + quad)) << "r " << r;
    EXPECT_GT(quad, 1e-3);
    EXPECT_LT((crossGramMatrix(b, a, r) - C.transpose()).cwiseAbs().maxCoeff(), 1e-14 * (1 + C.cwiseAbs().maxCoeff()));
  }
}

TEST(Gram, Errors) {
  const BSpline a = quintic();
  EXPECT_THROW(derivativeGramMatrix(a, -1), InputError);
  const BSpline other(3, BSpline::clampedUniformKnots(3, 6, 0.0, 2.5), controlPoints(2, 6, 0.0));
  EXPECT_THROW(crossGramMatrix(a, other, 0), InputError);
}

}  // namespace
