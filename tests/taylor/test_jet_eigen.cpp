// Jets as Eigen scalars: products, mixed double/jet operations, norm, cross, transpose, solve,
// checked against entrywise double evaluation and exact identities of rotation matrices.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "contacto/taylor/jet.hpp"

using contacto::Jet;

namespace {

constexpr int K = 5;
using J = Jet<K>;
using Mat3J = Eigen::Matrix<J, 3, 3>;
using Vec3J = Eigen::Matrix<J, 3, 1>;

/// A random polynomial jet of degree <= deg (coefficients above deg are zero).
J randomPoly(std::mt19937& rng, int deg) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  J p;
  for (int j = 0; j <= deg; ++j) p[j] = u(rng);
  return p;
}

template <class M>
Eigen::MatrixXd evalAt(const M& m, double tau) {
  Eigen::MatrixXd r(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j).eval(tau);
  return r;
}

template <class M>
double maxCoeffAbs(const M& m, int from = 0) {
  double r = 0.0;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (int k = from; k <= M::Scalar::order; ++k) r = std::max(r, std::abs(m(i, j)[k]));
  return r;
}

/// R(t) = Rz(a t + b) Rx(c t): a rotation matrix of jets.
Mat3J rotation(const J& t) {
  const J z = 0.8 * t + 0.3, x = -1.1 * t;
  Mat3J Rz, Rx;
  Rz << cos(z), -sin(z), 0.0, sin(z), cos(z), 0.0, 0.0, 0.0, 1.0;
  Rx << 1.0, 0.0, 0.0, 0.0, cos(x), -sin(x), 0.0, sin(x), cos(x);
  return Rz * Rx;
}

}  // namespace

TEST(JetEigen, MatrixVectorAndMatrixProductsOfPolynomialsAreExact) {
  // Entries of degree <= 2: products have degree <= 4 <= K, so no truncation: the jet product
  // evaluated at tau equals the double product of the entries evaluated at tau.
  std::mt19937 rng(7);
  Mat3J A, B;
  Vec3J v;
  for (int i = 0; i < 3; ++i) {
    v(i) = randomPoly(rng, 2);
    for (int j = 0; j < 3; ++j) {
      A(i, j) = randomPoly(rng, 2);
      B(i, j) = randomPoly(rng, 2);
    }
  }
  const Vec3J Av = A * v;
  const Mat3J AB = A * B;
  const Mat3J AtB = A.transpose() * B;
  const Eigen::Matrix<J, 1, 3> vtA = v.transpose() * A;
  const J dot = v.dot(A.col(1));
  for (double tau = -1.0; tau <= 1.0; tau += 0.25) {
    const Eigen::MatrixXd a = evalAt(A, tau), b = evalAt(B, tau), x = evalAt(v, tau);
    EXPECT_LT((evalAt(Av, tau) - a * x).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((evalAt(AB, tau) - a * b).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((evalAt(AtB, tau) - a.transpose() * b).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((evalAt(vtA, tau) - x.transpose() * a).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_NEAR(dot.eval(tau), x.col(0).dot(a.col(1)), 1e-13);
  }
}

TEST(JetEigen, DynamicSizeProductsUseTheGeneralKernel) {
  // 12 x 12 dynamic matrices go through Eigen's blocked GEMM, not the lazy coefficient product.
  std::mt19937 rng(11);
  const int n = 12;
  Eigen::Matrix<J, Eigen::Dynamic, Eigen::Dynamic> A(n, n), B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      A(i, j) = randomPoly(rng, 2);
      B(i, j) = randomPoly(rng, 3);
    }
  const Eigen::Matrix<J, Eigen::Dynamic, Eigen::Dynamic> C = A * B;
  for (double tau : {-0.7, 0.0, 0.4})
    EXPECT_LT((evalAt(C, tau) - evalAt(A, tau) * evalAt(B, tau)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(JetEigen, MixedDoubleAndJetOperations) {
  std::mt19937 rng(3);
  Mat3J A;
  Vec3J v;
  for (int i = 0; i < 3; ++i) {
    v(i) = randomPoly(rng, 3);
    for (int j = 0; j < 3; ++j) A(i, j) = randomPoly(rng, 2);
  }
  const Eigen::Matrix3d D = Eigen::Matrix3d::Random();
  const Vec3J Dv = D * v;           // double matrix times jet vector
  const Mat3J AD = A * D;           // jet matrix times double matrix
  const Mat3J A2 = A * 2.0;         // times a double scalar
  const Mat3J A3 = 3.0 * A;         // double scalar on the left
  const Mat3J Ah = A / 2.0;
  const Vec3J sum = v + Eigen::Vector3d(1.0, 2.0, 3.0).cast<J>();
  for (double tau : {-0.5, 0.0, 0.8}) {
    const Eigen::MatrixXd a = evalAt(A, tau), x = evalAt(v, tau);
    EXPECT_LT((evalAt(Dv, tau) - D * x).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((evalAt(AD, tau) - a * D).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((evalAt(A2, tau) - 2.0 * a).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((evalAt(A3, tau) - 3.0 * a).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((evalAt(Ah, tau) - 0.5 * a).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((evalAt(sum, tau) - x - Eigen::Vector3d(1.0, 2.0, 3.0)).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(JetEigen, RotationIdentitiesHoldCoefficientwise) {
  const Mat3J R = rotation(J::variable(0.4));
  // R^T R = I: every coefficient of order >= 1 vanishes, c_0 is the identity.
  const Mat3J RtR = R.transpose() * R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(RtR(i, j)[0], i == j ? 1.0 : 0.0, 1e-14);
      for (int k = 1; k <= K; ++k) EXPECT_NEAR(RtR(i, j)[k], 0.0, 1e-13);
    }
  // Columns: x cross y = z.
  const Vec3J z = R.col(0).cross(R.col(1));
  EXPECT_LT(maxCoeffAbs(Vec3J(z - R.col(2))), 1e-13);
  // |R v| = |v| for a constant v: norm is a constant series.
  const Vec3J w = R * Eigen::Vector3d(1.0, -2.0, 0.5).cast<J>();
  const J nw = w.norm();
  EXPECT_NEAR(nw.value(), std::sqrt(5.25), 1e-14);
  for (int k = 1; k <= K; ++k) EXPECT_NEAR(nw[k], 0.0, 1e-13);
  EXPECT_NEAR(w.squaredNorm().value(), 5.25, 1e-13);
  // Norm of a zero vector stays finite.
  EXPECT_TRUE(isfinite(Vec3J::Zero().norm()));
}

TEST(JetEigen, NormNormalizedAndTruncationErrorAgainstDoubleEvaluation) {
  // Non-polynomial result: the truncation error of the order-K series shrinks like h^(K+1).
  const double t0 = 0.3;
  auto vecD = [](double t) { return Eigen::Vector3d(1.0 + t, std::sin(2 * t), 0.5 * t * t - 1.0); };
  const J t = J::variable(t0);
  const Vec3J v(1.0 + t, sin(2.0 * t), 0.5 * t * t - 1.0);
  const J n = v.norm();
  const Vec3J u = v.normalized();
  auto err = [&](double h) {
    double e = 0.0;
    for (int i = -10; i <= 10; ++i) {
      const double tau = h * i / 10.0;
      e = std::max(e, std::abs(n.eval(tau) - vecD(t0 + tau).norm()));
      e = std::max(e, (evalAt(u, tau) - vecD(t0 + tau).normalized()).cwiseAbs().maxCoeff());
    }
    return e;
  };
  const double e1 = err(0.05), e2 = err(0.025);
  EXPECT_LT(e2, 1e-9);
  EXPECT_GT(std::log2(e1 / e2), K + 0.6);
}

TEST(JetEigen, SolveAndInverseWithPivoting) {
  // Pivoting compares c_0 only; the solution satisfies A x = b coefficientwise.
  const J t = J::variable(0.2);
  Mat3J A;
  // Column 0 pivots on row 1 (|4 + 3 t^2| > |0.1 + t|, |exp t|): the LU must permute.
  A << 0.1 + t, 2.0, cos(t), 4.0 + 3.0 * t * t, -1.0, 1.0, exp(t), 0.5, 4.0 + sin(t);
  const Vec3J b(1.0 + t, t * t, -2.0);
  const Vec3J x = A.partialPivLu().solve(b);
  const double scale = std::max(1.0, maxCoeffAbs(x));
  EXPECT_LT(maxCoeffAbs(Vec3J(A * x - b)), 1e-14 * scale);
  const Mat3J Ai = A.inverse();
  const Mat3J I = A * Ai;
  EXPECT_LT(maxCoeffAbs(Mat3J(I - Mat3J::Identity())), 1e-14 * std::max(1.0, maxCoeffAbs(Ai)));
  // c_0 of the solution equals the double solve at tau = 0.
  const Eigen::Vector3d x0 = evalAt(A, 0.0).partialPivLu().solve(evalAt(b, 0.0));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x(i).value(), x0(i), 1e-13);
}
