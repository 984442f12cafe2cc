// Interval expansion with control-point Jacobians (interval_derivatives.hpp) against: central
// differences of the model layer's expansion (expandOnInterval, jointTorques on jets), forward-mode
// duals nested in the jets (exact, an independent route through the same kinematics), and the
// duration scaling checked against a real-time spline.
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/model/dynamics.hpp"
#include "contacto/model/expansion.hpp"
#include "contacto/model/joint_torques.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/trajectory/dual.hpp"
#include "contacto/trajectory/interval_derivatives.hpp"
#include "testing/data.hpp"

using namespace contacto;
using contacto::testing::robotFile;

namespace {

constexpr int K = 5;
using J = Jet<K>;

struct Robot {
  std::string name, right_foot, left_foot, hand;
};
void PrintTo(const Robot& r, std::ostream* os) { *os << r.name; }
const Robot kHrp2{"hrp2", "RLEG_LINK5", "LLEG_LINK5", "LARM_LINK6"};
const Robot kJvrc1{"jvrc1", "R_ANKLE_P_S", "L_ANKLE_P_S", "L_WRIST_Y_S"};

struct Problem {
  Model model;
  FixedRoot root;
  std::vector<LinkPoint> points;
  BSpline q;  // normalized time [0, 1]
};

Problem makeProblem(const Robot& r) {
  Model m = Model::fromUrdfFile(robotFile(r.name, r.name + ".urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  FixedRoot root(m, r.right_foot, Eigen::Isometry3d::Identity());
  std::vector<LinkPoint> pts;
  for (double x : {-0.08, 0.11})
    for (double y : {-0.06, 0.05}) pts.push_back(m.linkPoint(r.left_foot, Eigen::Vector3d(x, y, -0.1)));
  pts.push_back(m.linkPoint(r.hand, Eigen::Vector3d(0.02, -0.01, -0.12)));
  pts.push_back(m.linkPoint(r.right_foot, Eigen::Vector3d(0.05, 0.02, -0.1)));
  const int n = 12;
  Eigen::MatrixXd P(m.nq(), n);
  for (int i = 0; i < m.nq(); ++i)
    for (int k = 0; k < n; ++k) P(i, k) = q0[i] + 0.25 * std::sin(0.9 * i + 1.3 * k);
  BSpline q(5, BSpline::clampedUniformKnots(5, n, 0.0, 1.0), P);
  return {std::move(m), std::move(root), std::move(pts), std::move(q)};
}

using ForceJets = Eigen::Matrix<J, 3, Eigen::Dynamic>;

ForceJets someForces(int k) {
  ForceJets f(3, k);
  for (int pnt = 0; pnt < k; ++pnt)
    for (int a = 0; a < 3; ++a) {
      J x;
      for (int j = 0; j <= K; ++j) x[j] = (a == 2 && j == 0 ? 120.0 : 0.0) + 9 * std::sin(2.1 * pnt + a + 0.6 * j);
      f(a, pnt) = x;
    }
  return f;
}

/// Reference values by the model layer only (expansion in sigma, then the duration applied to the
/// inertial part), flattened coefficient-major per output: wrench, CoM, points, torques.
Eigen::VectorXd referenceValues(const Problem& s, const BSpline& q, double sa, double sb, double T,
                                const ForceJets& f) {
  const Model& m = s.model;
  DataJet<K> d(m);
  IntervalExpansion<K> e;
  expandOnInterval<K>(m, s.root, d, q, sa, sb, s.points, e);
  const Vector6<J> stat = -gravityWrench(m, d);
  const double lambda = 1.0 / (T * T);
  Eigen::Matrix<J, Eigen::Dynamic, 1> ti(m.nq()), tr(m.nq());
  jointTorques(m, s.root, d, s.points, f, ti, nullptr, TorqueTerms::Inertial);
  jointTorques(m, s.root, d, s.points, f, tr, nullptr, TorqueTerms::Static);
  std::vector<J> all;
  for (int i = 0; i < 6; ++i) all.push_back((e.wrench[i] - stat[i]) * lambda + stat[i]);
  for (int a = 0; a < 3; ++a) all.push_back(e.com[a]);
  for (const auto& p : e.points)
    for (int a = 0; a < 3; ++a) all.push_back(p[a]);
  for (int i = 0; i < m.nq(); ++i) all.push_back(ti[i] * lambda + tr[i]);
  Eigen::VectorXd v(static_cast<Eigen::Index>(all.size()) * (K + 1));
  for (std::size_t n = 0; n < all.size(); ++n)
    for (int j = 0; j <= K; ++j) v[static_cast<Eigen::Index>(n) * (K + 1) + j] = all[n][j];
  return v;
}

Eigen::VectorXd stackedValues(const IntervalDerivatives<K>& d) {
  std::vector<J> all;
  for (int i = 0; i < 6; ++i) all.push_back(d.wrench[i]);
  for (int a = 0; a < 3; ++a) all.push_back(d.com[a]);
  for (const auto& p : d.points)
    for (int a = 0; a < 3; ++a) all.push_back(p[a]);
  for (int i = 0; i < d.nq; ++i) all.push_back(d.torque[i]);
  Eigen::VectorXd v(static_cast<Eigen::Index>(all.size()) * (K + 1));
  for (std::size_t n = 0; n < all.size(); ++n)
    for (int j = 0; j <= K; ++j) v[static_cast<Eigen::Index>(n) * (K + 1) + j] = all[n][j];
  return v;
}

Eigen::MatrixXd stackedJacobian(const IntervalDerivatives<K>& d) {
  std::vector<const Eigen::MatrixXd*> blocks{&d.wrench_x, &d.com_x};
  for (const auto& p : d.points_x) blocks.push_back(&p);
  blocks.push_back(&d.torque_x);
  Eigen::Index rows = 0;
  for (auto* b : blocks) rows += b->rows();
  Eigen::MatrixXd Jx(rows, d.local_columns);
  rows = 0;
  for (auto* b : blocks) {
    Jx.middleRows(rows, b->rows()) = *b;
    rows += b->rows();
  }
  return Jx;
}

Eigen::VectorXd stackedDurationDerivative(const IntervalDerivatives<K>& d) {
  const Eigen::Index pts = 3 * (K + 1) * (1 + static_cast<Eigen::Index>(d.points.size()));
  Eigen::VectorXd v(d.wrench_T.size() + pts + d.torque_T.size());
  v << d.wrench_T, Eigen::VectorXd::Zero(pts), d.torque_T;
  return v;
}

class IntervalDerivativesOnRobots : public ::testing::TestWithParam<Robot> {};

constexpr double kSa = 0.3, kSb = 0.38;  // inside the span [2/7, 3/7]
constexpr double kT = 1.7;

TEST_P(IntervalDerivativesOnRobots, ValuesMatchTheModelLayer) {
  const Problem s = makeProblem(GetParam());
  const ForceJets f = someForces(static_cast<int>(s.points.size()));
  IntervalDerivatives<K> d(s.model, s.root, s.points, s.q.degree());
  expandWithDerivatives<K>(s.model, s.root, s.q, kSa, kSb, kT, d);
  torquesWithDerivatives<K>(s.model, s.root, f, d);
  const Eigen::VectorXd ref = referenceValues(s, s.q, kSa, kSb, kT, f), got = stackedValues(d);
  ASSERT_EQ(got.size(), ref.size());
  for (Eigen::Index i = 0; i < ref.size(); ++i) EXPECT_NEAR(got[i], ref[i], 1e-9 * (1 + std::abs(ref[i]))) << i;
}

TEST_P(IntervalDerivativesOnRobots, JacobiansMatchCentralDifferences) {
  const Problem s = makeProblem(GetParam());
  const ForceJets f = someForces(static_cast<int>(s.points.size()));
  IntervalDerivatives<K> d(s.model, s.root, s.points, s.q.degree());
  expandWithDerivatives<K>(s.model, s.root, s.q, kSa, kSb, kT, d);
  torquesWithDerivatives<K>(s.model, s.root, f, d);
  const Eigen::MatrixXd Jx = stackedJacobian(d);
  const int nq = s.model.nq(), p = s.q.degree();
  // Step 1e-4: the high coefficients of normalized-time jets reach ~1e6 (coefficient m carries
  // 1/m! of an m-th derivative in s), so rounding (~1e-16 |y| / h) dominates smaller steps.
  const double h = 1e-4;
  double worst = 0.0;
  for (int k = 0; k <= p; ++k)
    for (int c = 0; c < nq; ++c) {
      Eigen::MatrixXd P = s.q.controlPoints();
      BSpline qp = s.q, qm = s.q;
      P(c, d.basis.first + k) += h;
      qp.setControlPoints(P);
      P(c, d.basis.first + k) -= 2 * h;
      qm.setControlPoints(P);
      const Eigen::VectorXd fd =
          (referenceValues(s, qp, kSa, kSb, kT, f) - referenceValues(s, qm, kSa, kSb, kT, f)) / (2 * h);
      const Eigen::VectorXd an = Jx.col(static_cast<Eigen::Index>(k) * nq + c);
      const double scale = 1 + fd.cwiseAbs().maxCoeff();
      worst = std::max(worst, (an - fd).cwiseAbs().maxCoeff() / scale);
      Eigen::Index row = 0;
      (an - fd).cwiseAbs().maxCoeff(&row);
      ASSERT_LT((an - fd).cwiseAbs().maxCoeff(), 3e-7 * scale)
          << "control point " << k << " joint " << c << " row " << row << " an " << an[row] << " fd " << fd[row];
    }
  std::cout << "worst relative difference to central differences: " << worst << "\n";
  // Duration.
  const double hT = 1e-5;
  const Eigen::VectorXd fdT =
      (referenceValues(s, s.q, kSa, kSb, kT + hT, f) - referenceValues(s, s.q, kSa, kSb, kT - hT, f)) / (2 * hT);
  EXPECT_LT((stackedDurationDerivative(d) - fdT).cwiseAbs().maxCoeff(), 1e-6 * (1 + fdT.cwiseAbs().maxCoeff()));
  EXPECT_GT(fdT.cwiseAbs().maxCoeff(), 1.0);
  // Control points outside the span do not act: moving one leaves every value unchanged.
  Eigen::MatrixXd P = s.q.controlPoints();
  BSpline other = s.q;
  P.col(d.basis.first + p + 1).array() += 0.1;
  other.setControlPoints(P);
  EXPECT_EQ((referenceValues(s, other, kSa, kSb, kT, f) - referenceValues(s, s.q, kSa, kSb, kT, f)).cwiseAbs().maxCoeff(),
            0.0);
}

TEST_P(IntervalDerivativesOnRobots, ForwardModeDualsAgree) {
  // Dual<Jet<K>, p + 1> seeded, for one joint, with the basis polynomials b_k, b_k', b_k'' on q,
  // q', q'': the derivative parts of d_f and of the torques are exact columns of the Jacobian (T = 1).
  const Problem s = makeProblem(GetParam());
  const Model& m = s.model;
  const ForceJets f = someForces(static_cast<int>(s.points.size()));
  IntervalDerivatives<K> d(m, s.root, s.points, s.q.degree());
  expandWithDerivatives<K>(m, s.root, s.q, kSa, kSb, 1.0, d);
  torquesWithDerivatives<K>(m, s.root, f, d);
  constexpr int P1 = 6;
  ASSERT_EQ(s.q.degree() + 1, P1);
  using D = Dual<J, P1>;
  Data<D> dd(m);
  const Eigen::MatrixXd& B = d.basis.coefficients;
  const int nq = m.nq();
  Eigen::Matrix<D, 3, Eigen::Dynamic> fd(3, f.cols());
  for (Eigen::Index k = 0; k < f.cols(); ++k)
    for (int a = 0; a < 3; ++a) fd(a, k) = D(f(a, k));
  for (int c : {0, 3, nq / 2, nq - 1}) {
    for (int i = 0; i < nq; ++i) {
      J q, qd, qdd;
      for (int j = 0; j <= K; ++j) {
        q[j] = d.taylor(i, j);
        qd[j] = (j + 1) * d.taylor(i, j + 1);
        qdd[j] = (j + 1) * (j + 2) * d.taylor(i, j + 2);
      }
      dd.q[i] = D(q), dd.qd[i] = D(qd), dd.qdd[i] = D(qdd);
      if (i != c) continue;
      for (int k = 0; k < P1; ++k) {
        J b, bd, bdd;
        for (int j = 0; j <= K; ++j) {
          b[j] = B(j, k);
          bd[j] = (j + 1) * B(j + 1, k);
          bdd[j] = (j + 1) * (j + 2) * B(j + 2, k);
        }
        dd.q[i].derivative(k) = b, dd.qd[i].derivative(k) = bd, dd.qdd[i].derivative(k) = bdd;
      }
    }
    detail::forwardPositions(m, s.root, dd, dd.q);
    detail::forwardVelocities(s.root, dd, dd.qd);
    detail::forwardAccelerations(s.root, dd, dd.qd, dd.qdd);
    const Vector6<D> df = newtonEulerWrench(m, dd);
    Eigen::Matrix<D, Eigen::Dynamic, 1> tau(nq);
    jointTorques(m, s.root, dd, s.points, fd, tau);
    for (int k = 0; k < P1; ++k) {
      const Eigen::Index col = static_cast<Eigen::Index>(k) * nq + c;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j <= K; ++j) {
          const double an = d.wrench_x(i * (K + 1) + j, col);
          EXPECT_NEAR(df[i].derivative(k)[j], an, 1e-9 * (1 + std::abs(an))) << "wrench " << i << " joint " << c;
        }
      for (int i = 0; i < nq; ++i)
        for (int j = 0; j <= K; ++j) {
          const double an = d.torque_x(i * (K + 1) + j, col);
          EXPECT_NEAR(tau[i].derivative(k)[j], an, 1e-9 * (1 + std::abs(an))) << "torque " << i << " joint " << c;
        }
    }
  }
}

TEST_P(IntervalDerivativesOnRobots, DurationScalingMatchesARealTimeSpline) {
  // q(t) = Q(t / T): the same control points on knots scaled by T. Real-time jets in tau = T sigma
  // have coefficients y_m(tau) = Y_m(sigma) / T^m.
  const Problem s = makeProblem(GetParam());
  const Model& m = s.model;
  const double T = 2.3;
  IntervalDerivatives<K> d(m, s.root, s.points, s.q.degree());
  expandWithDerivatives<K>(m, s.root, s.q, kSa, kSb, T, d);
  const Eigen::Matrix3Xd none = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(s.points.size()));
  torquesWithDerivatives<K>(m, s.root, none, d);
  std::vector<double> knots = s.q.knots();
  for (double& u : knots) u *= T;
  const BSpline real(s.q.degree(), knots, s.q.controlPoints());
  DataJet<K> dj(m);
  IntervalExpansion<K> e;
  expandOnInterval<K>(m, s.root, dj, real, T * kSa, T * kSb, s.points, e);
  Eigen::Matrix<J, Eigen::Dynamic, 1> tau(m.nq());
  jointTorques(m, s.root, dj, s.points, none, tau);
  for (int j = 0; j <= K; ++j) {
    const double Tj = std::pow(T, j);
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(e.wrench[i][j] * Tj, d.wrench[i][j], 1e-9 * (1 + std::abs(d.wrench[i][j]))) << i << " " << j;
    for (int i = 0; i < m.nq(); ++i)
      EXPECT_NEAR(tau[i][j] * Tj, d.torque[i][j], 1e-9 * (1 + std::abs(d.torque[i][j]))) << i << " " << j;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(e.com[a][j] * Tj, d.com[a][j], 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Humanoids, IntervalDerivativesOnRobots, ::testing::Values(kHrp2, kJvrc1),
                         [](const auto& info) { return info.param.name; });

}  // namespace
