// The parametrization and the friction functions on Jet<K> inputs: the Taylor coefficients they
// produce, evaluated at sample tau, must equal the double evaluation on the inputs evaluated at
// tau. Input degrees are chosen so that no product exceeds order K (then truncation is exact and
// the comparison is to rounding): positions of degree 2, reduced forces of degree 3.
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/contact/friction.hpp"
#include "contacto/contact/wrench.hpp"
#include "contacto/taylor/jet.hpp"

using namespace contacto;

namespace {

constexpr int K = 5;
using J = Jet<K>;

J randomPoly(std::mt19937& rng, double c0, double scale, int degree) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  J x(c0 + scale * u(rng));
  for (int j = 1; j <= degree; ++j) x[j] = scale * u(rng);
  return x;
}

template <class M>
Eigen::MatrixXd evalAt(const M& m, double tau) {
  Eigen::MatrixXd r(m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) r(i, j) = m(i, j).eval(tau);
  return r;
}

Eigen::Matrix3Xd rootCorners() {  // HRP-2 right sole at half-sitting (world)
  Eigen::Matrix3Xd p(3, 4);
  p << -0.1, 0.13, 0.13, -0.1, -0.135, -0.135, -0.004, -0.004, 0, 0, 0, 0;
  return p;
}

}  // namespace

TEST(ContactJets, ForcesOnJetsMatchDoubleEvaluationAtSampleTau) {
  const FedParametrization fed(rootCorners(), 4);
  std::mt19937 rng(21);
  Eigen::Matrix<J, 6, 1> d;
  for (int c = 0; c < 6; ++c) d(c) = randomPoly(rng, c == 2 ? 550.0 : 0.0, 50.0, K);
  Eigen::Matrix<J, 3, Eigen::Dynamic> P(3, 4);
  const double left[3][4] = {{-0.1, 0.13, 0.13, -0.1}, {0.004, 0.004, 0.135, 0.135}, {0, 0, 0, 0}};
  for (int k = 0; k < 4; ++k)
    for (int a = 0; a < 3; ++a) P(a, k) = randomPoly(rng, left[a][k], 0.05, 2);
  Eigen::Matrix<J, Eigen::Dynamic, 1> ft(fed.reducedDimension());
  for (Eigen::Index i = 0; i < ft.size(); ++i) ft(i) = randomPoly(rng, 0.0, 100.0, 3);
  Eigen::Matrix<J, Eigen::Dynamic, 1> f(fed.forceDimension());
  fed.forces(d, P, ft, f);

  Eigen::Matrix<J, Eigen::Dynamic, Eigen::Dynamic> Zj(fed.forceDimension(), fed.reducedDimension());
  fed.nullSpaceMatrix(P, Zj);

  Eigen::Matrix3Xd all(3, 8);
  all.leftCols(4) = rootCorners();
  for (const double tau : {-0.1, -0.037, 0.0, 0.05, 0.1}) {
    const Eigen::Matrix<double, 6, 1> dt = evalAt(d, tau);
    const Eigen::Matrix3Xd Pt = evalAt(P, tau);
    const Eigen::VectorXd ftt = evalAt(ft, tau);
    Eigen::VectorXd fd(fed.forceDimension());
    fed.forces(dt, Pt, ftt, fd);
    const Eigen::VectorXd fjet = evalAt(f, tau);
    EXPECT_LE((fjet - fd).norm(), 1e-12 * fd.norm()) << "tau = " << tau;
    // Z's Taylor coefficients: Z(q(t)) at tau
    Eigen::MatrixXd Zd(fed.forceDimension(), fed.reducedDimension());
    fed.nullSpaceMatrix(Pt, Zd);
    EXPECT_LE((evalAt(Zj, tau) - Zd).norm(), 1e-13 * Zd.norm()) << "tau = " << tau;
    // and Newton-Euler holds at every tau
    all.rightCols(4) = Pt;
    EXPECT_LE(wrenchResidual(all, fd, dt).norm(), 1e-12 * dt.norm());
  }
  // Newton-Euler holds coefficient by coefficient on the jets themselves
  Eigen::Matrix<J, 3, Eigen::Dynamic> allJ(3, 8);
  for (int k = 0; k < 4; ++k)
    for (int a = 0; a < 3; ++a) allJ(a, k) = J(rootCorners()(a, k));
  allJ.rightCols(4) = P;
  const Eigen::Matrix<J, 6, 1> r = wrenchResidual(allJ, f, d);
  for (int c = 0; c < 6; ++c)
    for (int j = 0; j <= K; ++j) EXPECT_NEAR(r(c)[j], 0.0, 1e-12 * 600.0) << c << "," << j;
}

TEST(ContactJets, FrictionFunctionsOnJetsMatchDoubleEvaluation) {
  std::mt19937 rng(4);
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, -0.2, 1.0).normalized();
  const Eigen::Matrix3d R = [&] {
    Eigen::Matrix3d m;
    m.col(2) = n;
    m.col(0) = Eigen::Vector3d::UnitX() - n.x() * n;
    m.col(0).normalize();
    m.col(1) = n.cross(m.col(0));
    return m;
  }();
  const PointFrame fr{n, R.col(0), R.col(1)};
  const double mu = 0.6;
  Eigen::Matrix<J, 3, 1> f;
  for (int a = 0; a < 3; ++a) f(a) = randomPoly(rng, a == 2 ? 200.0 : 0.0, 40.0, 2);  // g_c has degree 4 <= K
  const J gn = normalFunction(n, f);
  const J gc = coneFunction(mu, n, f);
  const Eigen::Matrix<J, 4, 1> gp = pyramidFunctions(mu, fr, f);
  const Eigen::Matrix<J, 3, 1> grad = coneGradient(mu, n, f);
  for (const double tau : {-0.1, 0.0, 0.07}) {
    const Eigen::Vector3d ft = evalAt(f, tau);
    EXPECT_NEAR(gn.eval(tau), normalFunction(n, ft), 1e-12 * 200);
    EXPECT_NEAR(gc.eval(tau), coneFunction(mu, n, ft), 1e-12 * 4e4);
    EXPECT_LE((evalAt(gp, tau) - pyramidFunctions(mu, fr, ft)).norm(), 1e-12 * 200);
    EXPECT_LE((evalAt(grad, tau) - coneGradient(mu, n, ft)).norm(), 1e-12 * 400);
  }
}
