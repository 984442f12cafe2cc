// Taylor expansion on an interval: (1) against a second method, the momentum-rate route
// (forward kinematics on Jet<K+2> positions only, angular velocity from R' R^T, two time
// derivatives), (2) against double evaluation at many tau, with the error shrinking like h^(K+1).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "contacto/model/dynamics.hpp"
#include "contacto/model/expansion.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/spline/bspline.hpp"
#include "testing/data.hpp"

using namespace contacto;
using contacto::testing::robotFile;

namespace {

Eigen::Isometry3d lift(double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = z;
  return T;
}

/// Random polynomial trajectory around half-sitting: coefficient j of joint i ~ a / j!.
Eigen::MatrixXd randomTaylor(const Eigen::VectorXd& q0, int cols, unsigned seed, double a = 0.6) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd c(q0.size(), cols);
  double fact = 1;
  for (int j = 0; j < cols; ++j) {
    if (j > 0) fact *= j;
    for (int i = 0; i < q0.size(); ++i) c(i, j) = (j == 0 ? q0[i] + 0.1 * u(rng) : a * u(rng) / fact);
  }
  return c;
}

/// q, q', q'' of the polynomial at tau.
void evalPoly(const Eigen::MatrixXd& c, double tau, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) {
  const int n = static_cast<int>(c.cols());
  q.setZero(c.rows());
  qd.setZero(c.rows());
  qdd.setZero(c.rows());
  for (int j = n - 1; j >= 0; --j) q = q * tau + c.col(j);
  for (int j = n - 1; j >= 1; --j) qd = qd * tau + j * c.col(j);
  for (int j = n - 1; j >= 2; --j) qdd = qdd * tau + j * (j - 1) * c.col(j);
}

template <int K>
Vector3<Jet<K>> vee(const Matrix3<Jet<K>>& S) {
  return Vector3<Jet<K>>((S(2, 1) - S(1, 2)) * 0.5, (S(0, 2) - S(2, 0)) * 0.5, (S(1, 0) - S(0, 1)) * 0.5);
}

/// Second method: d_f = d/dt [P; L_O] - gravity wrench, from positions only.
template <int K>
Vector6<Jet<K>> wrenchFromMomentumRate(const Model& m, const FixedRoot& root, const Eigen::MatrixXd& c) {
  constexpr int N = K + 2;
  Data<Jet<N>> d(m);
  Eigen::Matrix<Jet<N>, Eigen::Dynamic, 1> q(m.nq());
  for (int i = 0; i < m.nq(); ++i)
    for (int j = 0; j <= N; ++j) q[i][j] = c(i, j);
  forwardKinematics(m, root, d, q);
  Vector3<Jet<K + 1>> P = Vector3<Jet<K + 1>>::Zero(), L = Vector3<Jet<K + 1>>::Zero();
  for (std::size_t b = 0; b < m.nbodies(); ++b) {
    const Body& body = m.bodies()[b];
    Vector3<Jet<K + 1>> cb, cd;
    Matrix3<Jet<K + 1>> R, Rd;
    for (int i = 0; i < 3; ++i) {
      cb[i] = truncate<K + 1>(d.com[b][i]);
      cd[i] = derivative(d.com[b][i]);
      for (int j = 0; j < 3; ++j) {
        R(i, j) = truncate<K + 1>(d.rotation[b](i, j));
        Rd(i, j) = derivative(d.rotation[b](i, j));
      }
    }
    const Vector3<Jet<K + 1>> w = vee<K + 1>(Matrix3<Jet<K + 1>>(Rd * R.transpose()));
    const Matrix3<Jet<K + 1>> Iw = R * body.inertia.cast<Jet<K + 1>>() * R.transpose();
    P += cd * body.mass;
    L += cb.cross(cd) * body.mass + Iw * w;
  }
  Vector6<Jet<K>> df;
  const Eigen::Vector3d Mg = m.totalMass() * m.gravity();
  Vector3<Jet<K>> com = Vector3<Jet<K>>::Zero();
  for (std::size_t b = 0; b < m.nbodies(); ++b)
    for (int i = 0; i < 3; ++i) com[i] += truncate<K>(d.com[b][i]) * (m.bodies()[b].mass / m.totalMass());
  const Vector3<Jet<K>> Mc = com.cross(Mg.cast<Jet<K>>());
  for (int i = 0; i < 3; ++i) {
    df[i] = derivative(P[i]) - Mg[i];
    df[3 + i] = derivative(L[i]) - Mc[i];
  }
  return df;
}

std::vector<LinkPoint> soleCorners(const Model& m) {
  std::vector<LinkPoint> pts;
  for (const char* foot : {"RLEG_LINK5", "LLEG_LINK5"})
    for (double x : {-0.1, 0.13})
      for (double y : {-0.075, 0.056}) pts.push_back(m.linkPoint(foot, Eigen::Vector3d(x, y, -0.105)));
  return pts;
}

}  // namespace

TEST(Expansion, MatchesMomentumRateRoute) {
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  constexpr int K = 5;
  const Eigen::MatrixXd c = randomTaylor(q0, K + 3, 7);
  for (const char* root_link : {"RLEG_LINK5", "BODY"}) {
    const FixedRoot root(m, root_link, lift(0.1));
    DataJet<K> d(m);
    IntervalExpansion<K> out;
    expandOnInterval<K>(m, root, d, c, soleCorners(m), out);
    const Vector6<Jet<K>> ref = wrenchFromMomentumRate<K>(m, root, c);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j <= K; ++j) {
        const double scale = 1.0 + std::abs(ref[i][j]);
        EXPECT_NEAR(out.wrench[i][j], ref[i][j], 1e-9 * scale) << root_link << " component " << i << " coeff " << j;
      }
  }
}

template <int K>
void checkConvergence(const char* robot, const char* urdf, const char* root_link, unsigned seed) {
  const Model m = Model::fromUrdfFile(robotFile(robot, urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(robot, "halfsitting.yaml"));
  const Eigen::MatrixXd c = randomTaylor(q0, K + 3, seed, 1.5);
  const FixedRoot root(m, root_link, Eigen::Isometry3d::Identity());
  std::vector<LinkPoint> pts{m.linkPoint(m.urdfRootLink(), Eigen::Vector3d(0.1, 0.2, 0.3)),
                             LinkPoint{m.nlinks() - 1, Eigen::Vector3d(0.0, 0.05, -0.1)}};
  DataJet<K> dj(m);
  IntervalExpansion<K> out;
  expandOnInterval<K>(m, root, dj, c, pts, out);
  Data<double> d(m);
  Eigen::VectorXd q, qd, qdd;
  // At tau = 0 the jets' constant terms are the double values.
  evalPoly(c, 0.0, q, qd, qdd);
  const Vector6<double> df0 = newtonEulerWrench(m, root, d, q, qd, qdd);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(out.wrench[i][0], df0[i], 1e-10 * (1 + df0.norm()));
  for (std::size_t k = 0; k < pts.size(); ++k)
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(out.points[k][i][0], pointPosition(m, d, pts[k])[i], 1e-14);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out.com[i][0], centerOfMass(m, d)[i], 1e-14);
  // Max error over tau in [-h, h] for halving h: ratio ~ 2^(K+1).
  std::vector<double> err_df, err_p;
  for (double h : {0.16, 0.08, 0.04}) {
    double edf = 0, ep = 0;
    for (int s = -20; s <= 20; ++s) {
      const double tau = h * s / 20.0;
      evalPoly(c, tau, q, qd, qdd);
      const Vector6<double> df = newtonEulerWrench(m, root, d, q, qd, qdd);
      for (int i = 0; i < 6; ++i) edf = std::max(edf, std::abs(out.wrench[i].eval(tau) - df[i]));
      for (std::size_t k = 0; k < pts.size(); ++k)
        for (int i = 0; i < 3; ++i)
          ep = std::max(ep, std::abs(out.points[k][i].eval(tau) - pointPosition(m, d, pts[k])[i]));
    }
    err_df.push_back(edf);
    err_p.push_back(ep);
  }
  for (std::size_t i = 1; i < err_df.size(); ++i) {
    const double order_df = std::log2(err_df[i - 1] / err_df[i]);
    const double order_p = std::log2(err_p[i - 1] / err_p[i]);
    EXPECT_GT(order_df, K + 0.5) << robot << " errors " << err_df[i - 1] << " -> " << err_df[i];
    EXPECT_LT(order_df, K + 1.8) << robot << " errors " << err_df[i - 1] << " -> " << err_df[i];
    EXPECT_GT(order_p, K + 0.5) << robot << " errors " << err_p[i - 1] << " -> " << err_p[i];
    EXPECT_LT(order_p, K + 1.8) << robot << " errors " << err_p[i - 1] << " -> " << err_p[i];
  }
}

TEST(Expansion, ConvergesLikeHToTheKPlusOneHrp2Order5) { checkConvergence<5>("hrp2", "hrp2.urdf", "LLEG_LINK5", 11); }
TEST(Expansion, ConvergesLikeHToTheKPlusOneHrp2Order3) { checkConvergence<3>("hrp2", "hrp2.urdf", "RLEG_LINK5", 12); }
TEST(Expansion, ConvergesLikeHToTheKPlusOneJvrc1Order4) { checkConvergence<4>("jvrc1", "jvrc1.urdf", "R_ANKLE_P_S", 13); }

TEST(Expansion, RejectsBadSizes) {
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const FixedRoot root(m, "BODY", Eigen::Isometry3d::Identity());
  DataJet<5> d(m);
  IntervalExpansion<5> out;
  EXPECT_THROW(expandOnInterval<5>(m, root, d, Eigen::MatrixXd::Zero(m.nq(), 7), {}, out), NumericError);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(m.nq(), 8);
  c(3, 2) = std::nan("");
  EXPECT_THROW(expandOnInterval<5>(m, root, d, c, {}, out), NumericError);
}

TEST(Expansion, FromJointBSpline) {
  // The B-spline overload equals the coefficient overload fed with the spline's own Taylor
  // coefficients S^(j)(t_mid) / j! (de Boor evaluation, an independent route), for a degree below
  // and above K + 2; and it rejects an interval that straddles a knot.
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  const FixedRoot root(m, "RLEG_LINK5", Eigen::Isometry3d::Identity());
  constexpr int K = 5;
  for (int degree : {5, 9}) {
    const int n = degree + 4;
    const std::vector<double> knots = BSpline::clampedUniformKnots(degree, n, 0.0, 2.0);
    Eigen::MatrixXd P = 0.3 * Eigen::MatrixXd::Random(m.nq(), n);
    P.colwise() += q0;
    const BSpline spline(degree, knots, P);
    const double ta = knots[degree + 1] + 0.01, tb = ta + 0.2;  // inside the second span
    DataJet<K> d(m);
    IntervalExpansion<K> a, b;
    expandOnInterval<K>(m, root, d, spline, ta, tb, soleCorners(m), a);
    EXPECT_DOUBLE_EQ(a.t_mid, 0.5 * (ta + tb));
    EXPECT_DOUBLE_EQ(a.half_width, 0.1);
    Eigen::MatrixXd c(m.nq(), K + 3);
    double fact = 1;
    for (int j = 0; j < K + 3; ++j) {
      if (j > 0) fact *= j;
      c.col(j) = spline.evaluate(a.t_mid, j) / fact;
    }
    expandOnInterval<K>(m, root, d, c, soleCorners(m), b);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j <= K; ++j) EXPECT_NEAR(a.wrench[i][j], b.wrench[i][j], 1e-8 * (1 + std::abs(b.wrench[i][j])));
    for (std::size_t k = 0; k < a.points.size(); ++k)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j <= K; ++j) EXPECT_NEAR(a.points[k][i][j], b.points[k][i][j], 1e-9);
    EXPECT_THROW(expandOnInterval<K>(m, root, d, spline, knots[degree + 1] - 0.05, knots[degree + 1] + 0.05,
                                     soleCorners(m), a),
                 NumericError);
  }
}
