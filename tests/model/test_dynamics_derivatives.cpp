// Analytic partial derivatives of d_f, joint torques, CoM and contact points with respect to q, q',
// q'' (dynamics_derivatives.hpp) against central finite differences of the independent value
// functions (newtonEulerWrench, jointTorques, centerOfMass, pointPosition), in double and on jets.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/model/dynamics.hpp"
#include "contacto/model/dynamics_derivatives.hpp"
#include "contacto/model/expansion.hpp"
#include "contacto/model/joint_torques.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "testing/data.hpp"

using namespace contacto;
using contacto::testing::robotFile;

namespace {

struct Robot {
  std::string name, urdf, base;
  double base_z;
  std::string right_foot, left_foot, hand;
};
void PrintTo(const Robot& r, std::ostream* os) { *os << r.name; }
const Robot kHrp2{"hrp2", "hrp2.urdf", "BODY", 0.648702, "RLEG_LINK5", "LLEG_LINK5", "LARM_LINK6"};
const Robot kJvrc1{"jvrc1", "jvrc1.urdf", "base_link", 0.8275, "R_ANKLE_P_S", "L_ANKLE_P_S", "L_WRIST_Y_S"};

std::vector<LinkPoint> contactPoints(const Model& m, const Robot& r) {
  std::vector<LinkPoint> pts;
  for (double x : {-0.08, 0.11})
    for (double y : {-0.06, 0.05}) pts.push_back(m.linkPoint(r.left_foot, Eigen::Vector3d(x, y, -0.1)));
  pts.push_back(m.linkPoint(r.hand, Eigen::Vector3d(0.02, -0.01, -0.12)));
  pts.push_back(m.linkPoint(r.right_foot, Eigen::Vector3d(0.05, 0.02, -0.1)));  // root body: fixed
  return pts;
}

Eigen::Matrix3Xd someForces(int k) {
  Eigen::Matrix3Xd f(3, k);
  for (int i = 0; i < k; ++i) f.col(i) << 10 * std::sin(0.7 * i), -6 * std::cos(1.1 * i), 150 + 20 * i;
  return f;
}

/// Every value the derivatives are taken of, computed by the independent functions.
struct Values {
  Vector6<double> wrench_inertial, wrench_static;
  Eigen::VectorXd tau_inertial, tau_static, tau_contact;
  Eigen::Vector3d com;
  std::vector<Eigen::Vector3d> points;
  /// [wrench inertial, static, tau = lambda tau_inertial + tau_static - tau_contact, CoM, points].
  Eigen::VectorXd flat(double lambda) const {
    const Eigen::Index nq = tau_inertial.size();
    Eigen::VectorXd v(12 + nq + 3 + 3 * static_cast<Eigen::Index>(points.size()));
    v << wrench_inertial, wrench_static, lambda * tau_inertial + tau_static - tau_contact, com,
        Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(points.size()));
    for (std::size_t k = 0; k < points.size(); ++k) v.segment<3>(12 + nq + 3 + 3 * k) = points[k];
    return v;
  }
};

Values values(const Model& m, const FixedRoot& root, const std::vector<LinkPoint>& pts, const Eigen::Matrix3Xd& f,
              const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  Data<double> d(m);
  Values v;
  const Vector6<double> df = newtonEulerWrench(m, root, d, q, qd, qdd);
  v.wrench_static = -gravityWrench(m, d);
  v.wrench_inertial = df - v.wrench_static;
  const int nq = m.nq();
  v.tau_inertial.resize(nq), v.tau_static.resize(nq), v.tau_contact.resize(nq);
  const Eigen::Matrix3Xd none = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(pts.size()));
  jointTorques(m, root, d, pts, none, v.tau_inertial, nullptr, TorqueTerms::Inertial);
  jointTorques(m, root, d, pts, none, v.tau_static, nullptr, TorqueTerms::Static);
  // Contact torques alone: static terms without gravity give -tau_contact.
  jointTorques(m, root, d, pts, f, v.tau_contact, nullptr, TorqueTerms::Static, Eigen::Vector3d::Zero());
  v.tau_contact = -v.tau_contact;
  v.com = centerOfMass(m, d);
  for (const LinkPoint& p : pts) v.points.push_back(pointPosition(m, d, p));
  return v;
}

class DerivativesOnRobots : public ::testing::TestWithParam<Robot> {};

TEST_P(DerivativesOnRobots, DoubleDerivativesMatchFiniteDifferences) {
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const int nq = m.nq();
  Eigen::Isometry3d foot = Eigen::Isometry3d::Identity();
  foot.translation() << 0.1, -0.2, 0.05;
  const FixedRoot root(m, r.right_foot, foot);
  const std::vector<LinkPoint> pts = contactPoints(m, r);
  const Eigen::Matrix3Xd f = someForces(static_cast<int>(pts.size()));
  Eigen::VectorXd q(nq), qd(nq), qdd(nq);
  for (int i = 0; i < nq; ++i) {
    q[i] = q0[i] + 0.3 * std::sin(1.9 * i + 0.4);
    qd[i] = 1.2 * std::cos(0.8 * i + 0.1);
    qdd[i] = 3.0 * std::sin(2.3 * i - 0.5);
  }
  Data<double> d(m);
  forwardKinematics(m, root, d, q, qd, qdd);
  DynamicsDerivatives<double> dd(m, root, pts);
  dynamicsDerivatives(m, root, d, dd);

  // Values agree with the independent functions.
  const Values v = values(m, root, pts, f, q, qd, qdd);
  const double ws = 1 + v.wrench_static.norm(), ts = 1 + v.tau_static.norm();
  EXPECT_LT((dd.wrench_inertial - v.wrench_inertial).norm(), 1e-11 * ws);
  EXPECT_LT((dd.wrench_static - v.wrench_static).norm(), 1e-11 * ws);
  EXPECT_LT((dd.torque_inertial - v.tau_inertial).norm(), 1e-11 * ts);
  EXPECT_LT((dd.torque_static - v.tau_static).norm(), 1e-11 * ts);

  // Central differences in q, q', q''; torques combined with lambda (1, and a normalized-time 1/T^2).
  for (double lambda : {1.0, 0.37}) {
    torqueDerivatives(m, root, f, dd, lambda);
    EXPECT_LT((dd.torque_contact - v.tau_contact).norm(), 1e-11 * ts);
    const double h = 1e-6;
    auto check = [&](int which, const Eigen::MatrixXd& analytic, int offset, int rows, const char* what) {
      Eigen::MatrixXd fd(rows, nq);
      for (int c = 0; c < nq; ++c) {
        Eigen::VectorXd qp = q, qm = q, qdp = qd, qdm = qd, qddp = qdd, qddm = qdd;
        Eigen::VectorXd* plus = which == 0 ? &qp : which == 1 ? &qdp : &qddp;
        Eigen::VectorXd* minus = which == 0 ? &qm : which == 1 ? &qdm : &qddm;
        (*plus)[c] += h, (*minus)[c] -= h;
        fd.col(c) = (values(m, root, pts, f, qp, qdp, qddp).flat(lambda).segment(offset, rows) -
                     values(m, root, pts, f, qm, qdm, qddm).flat(lambda).segment(offset, rows)) /
                    (2 * h);
      }
      const double scale = 1 + fd.cwiseAbs().maxCoeff();
      const double err = (analytic - fd).cwiseAbs().maxCoeff();
      EXPECT_LT(err, 2e-7 * scale) << r.name << " " << what << " max |fd| " << scale << " lambda " << lambda;
    };
    const int to = 12, co = 12 + nq, po = co + 3;
    check(0, dd.torque_q, to, nq, "d tau / dq");
    check(1, dd.torque_qd, to, nq, "d tau / dq'");
    check(2, dd.torque_qdd, to, nq, "d tau / dq''");
    if (lambda != 1.0) continue;
    check(0, dd.wrench_inertial_q, 0, 6, "d wrench_inertial / dq");
    check(1, dd.wrench_inertial_qd, 0, 6, "d wrench_inertial / dq'");
    check(2, dd.wrench_inertial_qdd, 0, 6, "d wrench_inertial / dq''");
    check(0, dd.wrench_static_q, 6, 6, "d wrench_static / dq");
    check(0, dd.com_q, co, 3, "d com / dq");
    for (std::size_t k = 0; k < pts.size(); ++k) check(0, dd.point_q[k], po + 3 * static_cast<int>(k), 3, "d p_k / dq");
    // The mass matrix is symmetric.
    EXPECT_LT((dd.torque_qdd - dd.torque_qdd.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  }
  // d tau_contact / d f_k = J_k^T by differences in the force.
  for (std::size_t k = 0; k < pts.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      Eigen::Matrix3Xd fp = f, fm = f;
      fp(a, static_cast<Eigen::Index>(k)) += 1.0, fm(a, static_cast<Eigen::Index>(k)) -= 1.0;  // linear: exact
      const Eigen::VectorXd fd =
          (values(m, root, pts, fp, q, qd, qdd).tau_contact - values(m, root, pts, fm, q, qd, qdd).tau_contact) / 2.0;
      EXPECT_LT((dd.point_q[k].row(a).transpose() - fd).cwiseAbs().maxCoeff(), 1e-10) << k << " " << a;
    }
}

TEST_P(DerivativesOnRobots, JetDerivativesMatchFiniteDifferencesOfJetCoefficients) {
  // On jets the derivatives are per instant: a constant change of q_i (or q'_i, q''_i) over the
  // interval. Finite differences of every Taylor coefficient, jets built independently for q, q', q''.
  constexpr int K = 4;
  using J = Jet<K>;
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const int nq = m.nq();
  const FixedRoot root(m, r.right_foot, Eigen::Isometry3d::Identity());
  const std::vector<LinkPoint> pts = contactPoints(m, r);
  const int k = static_cast<int>(pts.size());
  Eigen::MatrixXd cq(nq, K + 1), cqd(nq, K + 1), cqdd(nq, K + 1);
  for (int i = 0; i < nq; ++i)
    for (int j = 0; j <= K; ++j) {
      cq(i, j) = (j == 0 ? q0[i] : 0.0) + 0.3 * std::sin(1.9 * i + j) / (j + 1);
      cqd(i, j) = 1.1 * std::cos(0.8 * i + 2 * j) / (j + 1);
      cqdd(i, j) = 2.5 * std::sin(2.3 * i - j) / (j + 1);
    }
  Eigen::Matrix<J, 3, Eigen::Dynamic> fj(3, k);
  for (int p = 0; p < k; ++p)
    for (int a = 0; a < 3; ++a) {
      J x;
      for (int j = 0; j <= K; ++j) x[j] = (a == 2 && j == 0 ? 150.0 : 0.0) + 8 * std::sin(3.1 * p + a + 1.7 * j);
      fj(a, p) = x;
    }
  auto load = [&](DataJet<K>& d, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c) {
    for (int i = 0; i < nq; ++i)
      for (int j = 0; j <= K; ++j) d.q[i][j] = a(i, j), d.qd[i][j] = b(i, j), d.qdd[i][j] = c(i, j);
    detail::forwardPositions(m, root, d, d.q);
    detail::forwardVelocities(root, d, d.qd);
    detail::forwardAccelerations(root, d, d.qd, d.qdd);
  };
  DataJet<K> d(m);
  DynamicsDerivatives<J> dd(m, root, pts);
  load(d, cq, cqd, cqdd);
  const double lambda = 0.61;
  dynamicsDerivatives(m, root, d, dd);
  torqueDerivatives(m, root, fj, dd, lambda);
  // Flattened coefficients of every value (wrench inertial + static, torques, CoM, points).
  auto flat = [&](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c) {
    DataJet<K> dj(m);
    DynamicsDerivatives<J> v(m, root, pts);
    load(dj, a, b, c);
    dynamicsDerivatives(m, root, dj, v);
    std::vector<J> all;
    for (int i = 0; i < 6; ++i) all.push_back(v.wrench_inertial[i]), all.push_back(v.wrench_static[i]);
    // Torque values by jointTorques (independent of the derivative code), lambda inertial + rest.
    Eigen::Matrix<J, Eigen::Dynamic, 1> ti(nq), tr(nq);
    jointTorques(m, root, dj, pts, fj, ti, nullptr, TorqueTerms::Inertial);
    jointTorques(m, root, dj, pts, fj, tr, nullptr, TorqueTerms::Static);
    for (int i = 0; i < nq; ++i) all.push_back(ti[i] * lambda + tr[i]);
    const Vector3<J> c3 = centerOfMass(m, dj);
    for (int a3 = 0; a3 < 3; ++a3) all.push_back(c3[a3]);
    for (const LinkPoint& p : pts) {
      const Vector3<J> x = pointPosition(m, dj, p);
      for (int a3 = 0; a3 < 3; ++a3) all.push_back(x[a3]);
    }
    Eigen::VectorXd out(static_cast<Eigen::Index>(all.size()) * (K + 1));
    for (std::size_t n = 0; n < all.size(); ++n)
      for (int j = 0; j <= K; ++j) out[static_cast<Eigen::Index>(n) * (K + 1) + j] = all[n][j];
    return out;
  };
  // The analytic derivatives in the same layout.
  auto analytic = [&](int which, int c) {
    std::vector<J> all;
    for (int i = 0; i < 6; ++i) {
      all.push_back(which == 0 ? dd.wrench_inertial_q(i, c) : which == 1 ? dd.wrench_inertial_qd(i, c) : dd.wrench_inertial_qdd(i, c));
      all.push_back(which == 0 ? dd.wrench_static_q(i, c) : J(0.0));
    }
    for (int i = 0; i < nq; ++i)
      all.push_back(which == 0 ? dd.torque_q(i, c) : which == 1 ? dd.torque_qd(i, c) : dd.torque_qdd(i, c));
    for (int a3 = 0; a3 < 3; ++a3) all.push_back(which == 0 ? dd.com_q(a3, c) : J(0.0));
    for (std::size_t p = 0; p < pts.size(); ++p)
      for (int a3 = 0; a3 < 3; ++a3) all.push_back(which == 0 ? dd.point_q[p](a3, c) : J(0.0));
    Eigen::VectorXd out(static_cast<Eigen::Index>(all.size()) * (K + 1));
    for (std::size_t n = 0; n < all.size(); ++n)
      for (int j = 0; j <= K; ++j) out[static_cast<Eigen::Index>(n) * (K + 1) + j] = all[n][j];
    return out;
  };
  const double h = 1e-6;
  double worst = 0.0;
  for (int which = 0; which < 3; ++which)
    for (int c = 0; c < nq; c += 3) {  // every third coordinate: legs, torso and arms all covered
      Eigen::MatrixXd p[3] = {cq, cqd, cqdd}, mm[3] = {cq, cqd, cqdd};
      p[which](c, 0) += h, mm[which](c, 0) -= h;
      const Eigen::VectorXd fd = (flat(p[0], p[1], p[2]) - flat(mm[0], mm[1], mm[2])) / (2 * h);
      const Eigen::VectorXd an = analytic(which, c);
      const double scale = 1 + fd.cwiseAbs().maxCoeff();
      const double err = (an - fd).cwiseAbs().maxCoeff();
      worst = std::max(worst, err / scale);
      EXPECT_LT(err, 3e-7 * scale) << r.name << " which " << which << " coordinate " << m.jointNames()[c];
    }
  EXPECT_GT(worst, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Humanoids, DerivativesOnRobots, ::testing::Values(kHrp2, kJvrc1),
                         [](const auto& info) { return info.param.name; });

}  // namespace
