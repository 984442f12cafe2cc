// FED-compatible parametrization (eqs. (9)-(11)) checked against independent references: the
// Newton-Euler wrench built directly from [I; [p]_x], null-space rank by SVD, surjectivity.
#include <random>
#include <string>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "contacto/contact/contact_set.hpp"
#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/contact/wrench.hpp"
#include "contacto/core/error.hpp"
#include "testing/data.hpp"

using namespace contacto;

namespace {

struct Placement {
  Eigen::Matrix3Xd root, moving;
};

// Both soles at half-sitting, axes aligned with the world: corner world position = link origin
// + corner (link frame). HRP-2: RLEG_LINK5 at (0, -0.06, 0.105) (brief), LLEG_LINK5 mirrored at
// (0, 0.06, 0.105). JVRC-1: ankle frames at height 0.1077 (soles at z = 0), y = -+0.096 (the exact
// lateral placement does not matter for these identities).
Placement place(const std::string& robot, const std::string& root, const Eigen::Vector3d& rootOrigin,
                const Eigen::Vector3d& otherOrigin) {
  ContactSetOptions opt;
  opt.mu = 0.7;
  opt.root = root;
  const ContactSet set = loadContactSet(contacto::testing::robotFile(robot, "contacts.yaml"), opt);
  Placement p;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = rootOrigin;
  p.root = set.rootPointsWorld(T);
  const ContactSurface& other = set.surface(set.order()[1]);
  p.moving = other.points.colwise() + otherOrigin;
  return p;
}

Placement hrp2() { return place("hrp2", "RightFoot", {0, -0.06, 0.105}, {0, 0.06, 0.105}); }
Placement jvrc1() {
  return place("jvrc1", "LeftFoot", {0, 0.096, 0.10773589462041855}, {0, -0.096, 0.10773589462041855});
}

// Independent Newton-Euler map [A(p_1) ... A(p_k)], A(p) = [I_3; [p]_x].
Eigen::MatrixXd wrenchMap(const Eigen::Matrix3Xd& points) {
  Eigen::MatrixXd A(6, 3 * points.cols());
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(a);
      A.block<3, 1>(0, 3 * k + a) = e;
      A.block<3, 1>(3, 3 * k + a) = points.col(k).cross(e);
    }
  }
  return A;
}

Eigen::Matrix3Xd concat(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  Eigen::Matrix3Xd c(3, a.cols() + b.cols());
  c << a, b;
  return c;
}

class FedRobots : public ::testing::TestWithParam<std::string> {
 protected:
  Placement placement() const { return GetParam() == "hrp2" ? hrp2() : jvrc1(); }
};

}  // namespace

TEST_P(FedRobots, NewtonEulerHoldsForRandomWrenchMovingPointsAndReducedForces) {
  const Placement pl = placement();
  const FedParametrization fed(pl.root, pl.moving.cols());
  ASSERT_EQ(fed.reducedDimension(), 18);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 6, 1> d;
    for (int c = 0; c < 3; ++c) d(c) = 600.0 * u(rng);
    for (int c = 3; c < 6; ++c) d(c) = 80.0 * u(rng);
    Eigen::Matrix3Xd moving = pl.moving;
    for (Eigen::Index i = 0; i < moving.size(); ++i) moving.data()[i] += 0.3 * u(rng);  // the body moves
    Eigen::VectorXd ft(fed.reducedDimension());
    for (Eigen::Index i = 0; i < ft.size(); ++i) ft(i) = 300.0 * u(rng);
    Eigen::VectorXd f(fed.forceDimension());
    fed.forces(d, moving, ft, f);
    const Eigen::Matrix<double, 6, 1> r = wrenchResidual(concat(pl.root, moving), f, d);
    worst = std::max(worst, r.norm() / d.norm());  // relative to the wrench to balance
    // the moving forces are f~'s tail (identity block of Z)
    EXPECT_EQ(f.tail(12), ft.tail(12));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST_P(FedRobots, ZSpansTheNullSpaceOfTheWrenchMapAndMatchesForces) {
  const Placement pl = placement();
  const FedParametrization fed(pl.root, pl.moving.cols());
  Eigen::Matrix3Xd moving = pl.moving;
  moving.row(2).array() += 0.05;  // lifted, tilted foot: a generic configuration
  moving(0, 1) += 0.02;
  const Eigen::MatrixXd A = wrenchMap(concat(pl.root, moving));
  Eigen::MatrixXd Z(fed.forceDimension(), fed.reducedDimension());
  fed.nullSpaceMatrix(moving, Z);
  EXPECT_LE((A * Z).norm(), 1e-12 * A.norm() * Z.norm());
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Z);
  EXPECT_GT(svd.singularValues().minCoeff(), 1e-3 * svd.singularValues().maxCoeff());  // rank 3k - 6
  // A Y = I: Y d_f is a particular solution
  EXPECT_TRUE((A * fed.Y()).isApprox(Eigen::Matrix<double, 6, 6>::Identity(), 1e-12));
  // second route: f = Y d + Z f~ (dense matrices) equals the allocation-free evaluation
  Eigen::Matrix<double, 6, 1> d;
  d << 10, -20, 560, 3, -40, 2;
  const Eigen::VectorXd ft = Eigen::VectorXd::LinSpaced(fed.reducedDimension(), -40, 90);
  Eigen::VectorXd f(fed.forceDimension()), fp(fed.forceDimension());
  fed.forces(d, moving, ft, f);
  fed.particularForces(d, fp);
  EXPECT_TRUE(fp.isApprox(fed.Y() * d, 1e-14));
  EXPECT_TRUE(f.isApprox(fed.Y() * d + Z * ft, 1e-13));
  // the upper-right block is X(q)
  Eigen::MatrixXd X(12, 12);
  fed.movingBlock(moving, X);
  EXPECT_TRUE(X.isApprox(Z.block(0, 6, 12, 12)));
  EXPECT_TRUE(Z.block(0, 0, 12, 6).isApprox(fed.rootNullBlock()));
  EXPECT_TRUE(Z.bottomRightCorner(12, 12).isIdentity());
  EXPECT_TRUE(Z.bottomLeftCorner(12, 6).isZero());
}

TEST_P(FedRobots, ParametrizationIsSurjective) {
  const Placement pl = placement();
  const FedParametrization fed(pl.root, pl.moving.cols());
  const Eigen::MatrixXd A = wrenchMap(concat(pl.root, pl.moving));
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 100.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd f0(fed.forceDimension());
    for (Eigen::Index i = 0; i < f0.size(); ++i) f0(i) = g(rng);
    const Eigen::Matrix<double, 6, 1> d = A * f0;  // any f solves A f = d for its own d
    const Eigen::VectorXd ft = fed.reduce(f0);
    Eigen::VectorXd f(fed.forceDimension());
    fed.forces(d, pl.moving, ft, f);
    EXPECT_LE((f - f0).norm(), 1e-12 * f0.norm());
  }
}

INSTANTIATE_TEST_SUITE_P(Soles, FedRobots, ::testing::Values("hrp2", "jvrc1"));

TEST(FedParametrization, MinimalRootAndSingleSupport) {
  // 3 non-collinear root points: f~ has 3 root components; single support: no moving points.
  Eigen::Matrix3Xd tri(3, 3);
  tri << 0, 0.2, 0, 0, 0, 0.1, 0, 0, 0;
  const FedParametrization fed(tri, 0);
  EXPECT_EQ(fed.reducedDimension(), 3);
  Eigen::Matrix<double, 6, 1> d;
  d << 1, 2, 500, -4, 5, 0.3;
  const Eigen::Vector3d ft(10, -20, 30);
  Eigen::VectorXd f(9);
  fed.forces(d, Eigen::Matrix3Xd(3, 0), ft, f);
  EXPECT_LE(wrenchResidual(tri, f, d).norm(), 1e-12 * d.norm());
}

TEST(FedParametrization, CollinearOrTooFewRootPointsAreAnInputError) {
  Eigen::Matrix3Xd line(3, 4);
  line << -0.1, 0.0, 0.1, 0.13, -0.05, 0.0, 0.05, 0.065, 0, 0, 0, 0;
  try {
    FedParametrization fed(line, 4);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rank 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FedParametrization(line.leftCols(2), 4), InputError);
  Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Zero(3, 4);
  EXPECT_THROW(FedParametrization(same, 0), InputError);
  line(0, 0) = std::nan("");
  EXPECT_THROW(FedParametrization(line, 0), NumericError);
}
