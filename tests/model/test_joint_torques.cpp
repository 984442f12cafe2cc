// Joint torques from the lower rows of the dynamics (joint_torques.hpp) against independent laws:
// closed-form Euler-Lagrange torques of a planar two-link arm and of a slider, URDF written both
// ways round (joints traversed forwards and backwards); on HRP-2 and JVRC-1 the Euler-Lagrange
// equations with the Lagrangian differentiated numerically, the power balance, three roots that
// must agree when both feet hold, the free-flyer rows, the static / inertial split and the jets.
#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/expansion.hpp"
#include "contacto/model/joint_torques.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "testing/data.hpp"

using namespace contacto;
using contacto::testing::robotFile;

namespace {

constexpr double kG = 9.81;

// ---- closed forms -------------------------------------------------------------------------

struct Arm {
  double m1 = 1.7, m2 = 0.9, l1 = 0.45, lc1 = 0.2, lc2 = 0.17, I1 = 0.031, I2 = 0.012;
};

std::string inertial(double m, double cx, double iyy) {
  // ixx, izz arbitrary (the motion is planar about y, they do not enter), chosen so that the body
  // is a rigid body's: every principal moment <= the sum of the two others.
  return "<inertial><origin xyz=\"" + std::to_string(cx) + " 0 0\"/><mass value=\"" + std::to_string(m) +
         "\"/><inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"" + std::to_string(iyy) +
         "\" iyz=\"0\" izz=\"0.02\"/></inertial>";
}

/// Shoulder at the world origin; both axes -y, so theta rotates x towards +z (angles from the
/// horizontal, gravity -z). URDF rooted at the base: q = (theta1, theta2).
std::string armForwardUrdf(const Arm& a) {
  return "<robot name=\"arm\"><link name=\"base\"/>"
         "<link name=\"link1\">" + inertial(a.m1, a.lc1, a.I1) + "</link>"
         "<link name=\"link2\">" + inertial(a.m2, a.lc2, a.I2) + "</link>"
         "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"link1\"/>"
         "<axis xyz=\"0 -1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"5\"/></joint>"
         "<joint name=\"j2\" type=\"revolute\"><parent link=\"link1\"/><child link=\"link2\"/>"
         "<origin xyz=\"" + std::to_string(a.l1) + " 0 0\"/>"
         "<axis xyz=\"0 -1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"5\"/></joint></robot>";
}

/// The same arm written from the tip: link2 is the URDF root, link1's frame sits at the elbow
/// (x along link1), the base hangs off link1 at -l1. Rooted at the base, theta = -q.
std::string armReversedUrdf(const Arm& a) {
  return "<robot name=\"arm_reversed\"><link name=\"link2\">" + inertial(a.m2, a.lc2, a.I2) + "</link>"
         "<link name=\"link1\">" + inertial(a.m1, a.lc1 - a.l1, a.I1) + "</link><link name=\"base\"/>"
         "<joint name=\"j2\" type=\"revolute\"><parent link=\"link2\"/><child link=\"link1\"/>"
         "<axis xyz=\"0 -1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"5\"/></joint>"
         "<joint name=\"j1\" type=\"revolute\"><parent link=\"link1\"/><child link=\"base\"/>"
         "<origin xyz=\"" + std::to_string(-a.l1) + " 0 0\"/>"
         "<axis xyz=\"0 -1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"5\"/></joint></robot>";
}

/// Textbook planar 2R arm (angles from the horizontal, relative elbow angle), gravity -z.
Eigen::Vector2d armTorques(const Arm& a, const Eigen::Vector2d& th, const Eigen::Vector2d& thd,
                           const Eigen::Vector2d& thdd) {
  const double c2 = std::cos(th[1]), s2 = std::sin(th[1]);
  const double M11 = a.I1 + a.I2 + a.m1 * a.lc1 * a.lc1 + a.m2 * (a.l1 * a.l1 + a.lc2 * a.lc2 + 2 * a.l1 * a.lc2 * c2);
  const double M12 = a.I2 + a.m2 * (a.lc2 * a.lc2 + a.l1 * a.lc2 * c2);
  const double M22 = a.I2 + a.m2 * a.lc2 * a.lc2;
  const double h = -a.m2 * a.l1 * a.lc2 * s2;
  const double g1 = (a.m1 * a.lc1 + a.m2 * a.l1) * kG * std::cos(th[0]) + a.m2 * a.lc2 * kG * std::cos(th[0] + th[1]);
  const double g2 = a.m2 * a.lc2 * kG * std::cos(th[0] + th[1]);
  return {M11 * thdd[0] + M12 * thdd[1] + h * (2 * thd[0] * thd[1] + thd[1] * thd[1]) + g1,
          M12 * thdd[0] + M22 * thdd[1] - h * thd[0] * thd[0] + g2};
}

Eigen::VectorXd torquesNoContacts(const Model& m, const FixedRoot& root, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  Data<double> d(m);
  forwardKinematics(m, root, d, q, qd, qdd);
  Eigen::VectorXd tau(m.nq());
  const Eigen::Matrix3Xd none(3, 0);
  jointTorques(m, root, d, {}, none, tau);
  return tau;
}

TEST(JointTorquesClosedForm, TwoLinkArmForwardUrdf) {
  const Arm a;
  const Model m = Model::fromUrdfString(armForwardUrdf(a));
  ASSERT_EQ(m.nq(), 2);
  const FixedRoot root(m, "base", Eigen::Isometry3d::Identity());
  for (const auto& [q, qd, qdd] : {std::tuple{Eigen::Vector2d(0.3, -0.7), Eigen::Vector2d(1.1, -2.0), Eigen::Vector2d(-3.0, 4.5)},
                                   std::tuple{Eigen::Vector2d(-1.2, 2.1), Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0)},
                                   std::tuple{Eigen::Vector2d(2.0, 0.4), Eigen::Vector2d(-0.6, 1.7), Eigen::Vector2d(2.2, 0.3)}}) {
    const Eigen::VectorXd tau = torquesNoContacts(m, root, q, qd, qdd);
    const Eigen::Vector2d ref = armTorques(a, q, qd, qdd);
    EXPECT_LT((tau - ref).norm(), 1e-12 * (1 + ref.norm())) << tau.transpose() << " vs " << ref.transpose();
  }
}

TEST(JointTorquesClosedForm, TwoLinkArmReversedUrdfRootedAtItsTip) {
  // Both joints are traversed backwards. The URDF convention (torque of the parent link on the
  // child about +axis, conjugate to q) gives tau_urdf = -tau(theta) with theta = -q.
  const Arm a;
  const Model m = Model::fromUrdfString(armReversedUrdf(a));
  ASSERT_EQ(m.nq(), 2);
  const int j1 = m.jointIndex("j1"), j2 = m.jointIndex("j2");
  const FixedRoot root(m, "base", Eigen::Isometry3d::Identity());
  ASSERT_TRUE(root.steps()[0].reversed && root.steps()[1].reversed);
  const Eigen::Vector2d th(0.3, -0.7), thd(1.1, -2.0), thdd(-3.0, 4.5);
  Eigen::VectorXd q(2), qd(2), qdd(2);
  q[j1] = -th[0], q[j2] = -th[1];
  qd[j1] = -thd[0], qd[j2] = -thd[1];
  qdd[j1] = -thdd[0], qdd[j2] = -thdd[1];
  // Same world configuration as the forward URDF (the CoM of link2 checks the geometry).
  Data<double> d(m);
  forwardKinematics(m, root, d, q);
  const Eigen::Vector3d c2 = d.com[m.links()[m.linkIndex("link2")].body];
  const Eigen::Vector3d c2_ref(a.l1 * std::cos(th[0]) + a.lc2 * std::cos(th[0] + th[1]), 0.0,
                               a.l1 * std::sin(th[0]) + a.lc2 * std::sin(th[0] + th[1]));
  ASSERT_LT((c2 - c2_ref).norm(), 1e-12);
  const Eigen::VectorXd tau = torquesNoContacts(m, root, q, qd, qdd);
  const Eigen::Vector2d ref = -armTorques(a, th, thd, thdd);
  EXPECT_NEAR(tau[j1], ref[0], 1e-12 * (1 + ref.norm()));
  EXPECT_NEAR(tau[j2], ref[1], 1e-12 * (1 + ref.norm()));
}

TEST(JointTorquesClosedForm, SliderBothWaysRound) {
  const double mass = 2.5;
  const std::string limit = "<limit lower=\"-1\" upper=\"1\" effort=\"100\" velocity=\"1\"/>";
  const std::string carriage = "<link name=\"carriage\"><inertial><mass value=\"2.5\"/>"
                               "<inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>";
  // base -> carriage, axis +z: tau = m (q'' + g).
  const Model fwd = Model::fromUrdfString("<robot name=\"s\"><link name=\"base\"/>" + carriage +
                                          "<joint name=\"slide\" type=\"prismatic\"><parent link=\"base\"/>"
                                          "<child link=\"carriage\"/><axis xyz=\"0 0 1\"/>" + limit + "</joint></robot>");
  // carriage -> base: the base sits q above the carriage, so the carriage is at z = -q and
  // tau (conjugate to q) = m (q'' - g).
  const Model rev = Model::fromUrdfString("<robot name=\"s\">" + carriage + "<link name=\"base\"/>"
                                          "<joint name=\"slide\" type=\"prismatic\"><parent link=\"carriage\"/>"
                                          "<child link=\"base\"/><axis xyz=\"0 0 1\"/>" + limit + "</joint></robot>");
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.2), qd = Eigen::VectorXd::Constant(1, -0.4),
                        qdd = Eigen::VectorXd::Constant(1, 1.3);
  const Eigen::VectorXd tf = torquesNoContacts(fwd, FixedRoot(fwd, "base", Eigen::Isometry3d::Identity()), q, qd, qdd);
  const Eigen::VectorXd tr = torquesNoContacts(rev, FixedRoot(rev, "base", Eigen::Isometry3d::Identity()), q, qd, qdd);
  EXPECT_NEAR(tf[0], mass * (qdd[0] + kG), 1e-12);
  EXPECT_NEAR(tr[0], mass * (qdd[0] - kG), 1e-12);
}

// ---- humanoids --------------------------------------------------------------------------------

struct Robot {
  std::string name, urdf, base;
  double base_z;
  std::string right_foot, left_foot, hand;
};

void PrintTo(const Robot& r, std::ostream* os) { *os << r.name; }

const Robot kHrp2{"hrp2", "hrp2.urdf", "BODY", 0.648702, "RLEG_LINK5", "LLEG_LINK5", "LARM_LINK6"};
const Robot kJvrc1{"jvrc1", "jvrc1.urdf", "base_link", 0.8275, "R_ANKLE_P_S", "L_ANKLE_P_S", "L_WRIST_Y_S"};

/// q_i(t) = q0_i + a_i sin(w_i t + phi_i).
struct Motion {
  Eigen::VectorXd q0, amp, freq, phase;
  Eigen::VectorXd q(double t) const { return q0 + amp.cwiseProduct((freq * t + phase).array().sin().matrix()); }
  Eigen::VectorXd qd(double t) const {
    return amp.cwiseProduct(freq).cwiseProduct((freq * t + phase).array().cos().matrix());
  }
  Eigen::VectorXd qdd(double t) const {
    return -amp.cwiseProduct(freq).cwiseProduct(freq).cwiseProduct((freq * t + phase).array().sin().matrix());
  }
};

Motion makeMotion(const Model& m, const Eigen::VectorXd& q0, double amplitude) {
  Motion mo{q0, Eigen::VectorXd(m.nq()), Eigen::VectorXd(m.nq()), Eigen::VectorXd(m.nq())};
  for (int i = 0; i < m.nq(); ++i) {
    mo.amp[i] = amplitude * (0.5 + 0.5 * std::sin(1.3 * i + 0.2));
    mo.freq[i] = 1.0 + 0.37 * (i % 5);
    mo.phase[i] = 0.7 * i;
  }
  return mo;
}

Eigen::Isometry3d poseAtPosture(const Model& m, const Robot& r, const std::string& link, const Eigen::VectorXd& q) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = r.base_z;
  return linkPoseFromBase(m, m.linkIndex(link), base, q);
}

/// Kinetic energy sum 1/2 m |c'|^2 + 1/2 w . I^w w (after forwardKinematics(q, qd)).
double kineticEnergy(const Model& m, const Data<double>& d) {
  double K = 0.0;
  for (std::size_t b = 0; b < m.nbodies(); ++b) {
    const Body& body = m.bodies()[b];
    const Eigen::Vector3d w = d.angular_velocity[b];
    const Eigen::Vector3d vc = d.linear_velocity[b] + w.cross(d.com[b]);
    const Eigen::Matrix3d Iw = d.rotation[b] * body.inertia * d.rotation[b].transpose();
    K += 0.5 * body.mass * vc.squaredNorm() + 0.5 * w.dot(Iw * w);
  }
  return K;
}

/// External points: the left sole's corners and a hand point (the root is the right sole).
std::vector<LinkPoint> externalPoints(const Model& m, const Robot& r) {
  std::vector<LinkPoint> pts;
  for (double x : {-0.08, 0.11})
    for (double y : {-0.06, 0.05}) pts.push_back(m.linkPoint(r.left_foot, Eigen::Vector3d(x, y, -0.1)));
  pts.push_back(m.linkPoint(r.hand, Eigen::Vector3d(0.02, -0.01, -0.12)));
  pts.push_back(m.linkPoint(r.right_foot, Eigen::Vector3d(0.05, 0.02, -0.1)));  // on the root body
  return pts;
}

Eigen::Matrix3Xd someForces(int k, double t) {
  Eigen::Matrix3Xd f(3, k);
  for (int i = 0; i < k; ++i) f.col(i) << 10 * std::sin(0.7 * i + t), -6 * std::cos(1.1 * i - t), 150 + 20 * i;
  return f;
}

class TorquesOnRobots : public ::testing::TestWithParam<Robot> {};

TEST_P(TorquesOnRobots, EulerLagrangeEquationsWithExternalForces) {
  // tau_i = d/dt dK/dq'_i - dK/dq_i + dV/dq_i - sum_k f_k . dp_k/dq_i, every derivative by finite
  // differences of the model's energy and point positions (independent of the backward pass).
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const Motion mo = makeMotion(m, q0, 0.3);
  const FixedRoot root(m, r.right_foot, poseAtPosture(m, r, r.right_foot, q0));
  const std::vector<LinkPoint> pts = externalPoints(m, r);
  Data<double> d(m);
  auto K = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    forwardKinematics(m, root, d, q, qd);
    return kineticEnergy(m, d);
  };
  auto V = [&](const Eigen::VectorXd& q) {
    forwardKinematics(m, root, d, q);
    return -m.totalMass() * m.gravity().dot(centerOfMass(m, d));
  };
  auto contactWork = [&](const Eigen::VectorXd& q, const Eigen::Matrix3Xd& f) {  // sum f_k . p_k(q), f fixed
    forwardKinematics(m, root, d, q);
    double s = 0.0;
    for (std::size_t k = 0; k < pts.size(); ++k) s += f.col(k).dot(pointPosition(m, d, pts[k]));
    return s;
  };
  const int nq = m.nq();
  for (double t : {0.15, 0.8}) {
    const Eigen::Matrix3Xd f = someForces(static_cast<int>(pts.size()), t);
    forwardKinematics(m, root, d, mo.q(t), mo.qd(t), mo.qdd(t));
    Eigen::VectorXd tau(nq);
    jointTorques(m, root, d, pts, f, tau);
    auto momentumRow = [&](double time, int i) {  // dK/dq'_i: K is quadratic in q', so exact
      Eigen::VectorXd qp = mo.qd(time), qm = qp;
      qp[i] += 1.0, qm[i] -= 1.0;
      return (K(mo.q(time), qp) - K(mo.q(time), qm)) / 2.0;
    };
    const double dt = 1e-4, h = 1e-6;
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i < nq; ++i) {
      const double dpdt = (momentumRow(t + dt, i) - momentumRow(t - dt, i)) / (2 * dt);
      Eigen::VectorXd qp = mo.q(t), qm = qp;
      qp[i] += h, qm[i] -= h;
      const double dKdq = (K(qp, mo.qd(t)) - K(qm, mo.qd(t))) / (2 * h);
      const double dVdq = (V(qp) - V(qm)) / (2 * h);
      const double dWdq = (contactWork(qp, f) - contactWork(qm, f)) / (2 * h);
      const double ref = dpdt - dKdq + dVdq - dWdq;
      worst = std::max(worst, std::abs(tau[i] - ref));
      scale = std::max(scale, std::abs(ref));
      EXPECT_NEAR(tau[i], ref, 2e-5 * (1 + std::abs(ref))) << r.name << " joint " << m.jointNames()[i] << " t=" << t;
    }
    EXPECT_GT(scale, 10.0);  // the test is not vacuous: torques of tens of N m
  }
}

TEST_P(TorquesOnRobots, PowerBalance) {
  // sum tau_i q'_i + sum_k f_k . p_k' + M g . c' = dK/dt (kinetic energy rate by central differences).
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const Motion mo = makeMotion(m, q0, 0.4);
  const FixedRoot root(m, r.right_foot, poseAtPosture(m, r, r.right_foot, q0));
  const std::vector<LinkPoint> pts = externalPoints(m, r);
  Data<double> d(m);
  for (double t : {0.0, 0.37, 1.3}) {
    const Eigen::Matrix3Xd f = someForces(static_cast<int>(pts.size()), t);
    const double dt = 1e-5;
    forwardKinematics(m, root, d, mo.q(t + dt), mo.qd(t + dt));
    const double Kp = kineticEnergy(m, d);
    forwardKinematics(m, root, d, mo.q(t - dt), mo.qd(t - dt));
    const double Km = kineticEnergy(m, d);
    forwardKinematics(m, root, d, mo.q(t), mo.qd(t), mo.qdd(t));
    Eigen::VectorXd tau(m.nq());
    jointTorques(m, root, d, pts, f, tau);
    double contact_power = 0.0;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const std::size_t b = m.links()[pts[k].link].body;
      const Eigen::Vector3d p = pointPosition(m, d, pts[k]);
      const Eigen::Vector3d v = d.linear_velocity[b] + d.angular_velocity[b].cross(p);
      contact_power += f.col(k).dot(v);
    }
    const Vector6<double> h = momentum(m, d, Vector3<double>(Vector3<double>::Zero()));
    const double gravity_power = m.gravity().dot(h.head<3>());  // M g . c'
    const double joint_power = tau.dot(mo.qd(t));
    const double dKdt = (Kp - Km) / (2 * dt);
    EXPECT_NEAR(joint_power + contact_power + gravity_power, dKdt, 1e-6 * (1 + std::abs(joint_power)))
        << r.name << " t=" << t << " joints " << joint_power << " contacts " << contact_power << " gravity "
        << gravity_power;
    EXPECT_GT(std::abs(joint_power), 1.0);
  }
}

TEST_P(TorquesOnRobots, FreeFlyerRowsAreTheNewtonEulerResidual) {
  // What reaches the root body is d_f - sum_k A(p_k) f_k (eq. (8)), root points included.
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const Motion mo = makeMotion(m, q0, 0.3);
  const FixedRoot root(m, r.right_foot, poseAtPosture(m, r, r.right_foot, q0));
  const std::vector<LinkPoint> pts = externalPoints(m, r);
  Data<double> d(m);
  const double t = 0.6;
  const Eigen::Matrix3Xd f = someForces(static_cast<int>(pts.size()), t);
  const Vector6<double> df = newtonEulerWrench(m, root, d, mo.q(t), mo.qd(t), mo.qdd(t));
  Vector6<double> expected = df;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector3d p = pointPosition(m, d, pts[k]);
    expected.head<3>() -= f.col(k);
    expected.tail<3>() -= p.cross(f.col(k));
  }
  Eigen::VectorXd tau(m.nq());
  Vector6<double> residual;
  jointTorques(m, root, d, pts, f, tau, &residual);
  EXPECT_LT((residual - expected).norm(), 1e-10 * (1 + df.norm()));
}

TEST_P(TorquesOnRobots, ThreeRootsAgreeWhenBothFeetHold) {
  // Legs frozen, upper body moving: rooting at the right sole, the left sole or the URDF root
  // describes the same world motion. With contact forces satisfying Newton-Euler on both soles,
  // every joint torque (legs included, traversed forwards from one sole and backwards from the
  // other) is the same physical quantity, and all free-flyer rows vanish.
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  Motion mo = makeMotion(m, q0, 0.4);
  const FixedRoot right(m, r.right_foot, poseAtPosture(m, r, r.right_foot, q0));
  const FixedRoot left(m, r.left_foot, poseAtPosture(m, r, r.left_foot, q0));
  for (std::size_t b = m.links()[m.linkIndex(r.left_foot)].body; b != right.rootBody();) {
    const TraversalStep& st = right.steps()[right.stepOfBody()[b]];
    mo.amp[st.coordinate] = 0.0;
    b = st.parent;
  }
  std::vector<LinkPoint> pts;
  for (const std::string& foot : {r.right_foot, r.left_foot})
    for (double x : {-0.08, 0.11})
      for (double y : {-0.06, 0.05}) pts.push_back(m.linkPoint(foot, Eigen::Vector3d(x, y, -0.1)));
  Data<double> d(m);
  for (double t : {0.1, 0.9}) {
    const Vector6<double> df = newtonEulerWrench(m, right, d, mo.q(t), mo.qd(t), mo.qdd(t));
    const FixedRoot base(m, m.urdfRootLink(), toIsometry(urdfRootPose(m, d)));
    // Left forces arbitrary; right forces: the minimum-norm solution of the Newton-Euler rows.
    Eigen::Matrix3Xd f = someForces(8, t);
    Eigen::MatrixXd A(6, 12);
    Vector6<double> rhs = df;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p = pointPosition(m, d, pts[k]);
      Eigen::Matrix<double, 6, 3> Ak;
      Ak << Eigen::Matrix3d::Identity(), (Eigen::Matrix3d() << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0).finished();
      if (k < 4)
        A.middleCols<3>(3 * k) = Ak;
      else
        rhs -= Ak * f.col(k);
    }
    const Eigen::VectorXd fr = A.completeOrthogonalDecomposition().solve(rhs);
    for (int k = 0; k < 4; ++k) f.col(k) = fr.segment<3>(3 * k);
    Eigen::VectorXd tau[3];
    Vector6<double> residual[3];
    int n = 0;
    for (const FixedRoot* root : {&right, &left, &base}) {
      forwardKinematics(m, *root, d, mo.q(t), mo.qd(t), mo.qdd(t));
      tau[n].resize(m.nq());
      jointTorques(m, *root, d, pts, f, tau[n], &residual[n]);
      ++n;
    }
    const double scale = 1 + tau[0].cwiseAbs().maxCoeff();
    EXPECT_GT(scale, 10.0);
    for (int i = 0; i < m.nq(); ++i) {
      EXPECT_NEAR(tau[1][i], tau[0][i], 1e-9 * scale) << r.name << " " << m.jointNames()[i];
      EXPECT_NEAR(tau[2][i], tau[0][i], 1e-9 * scale) << r.name << " " << m.jointNames()[i];
    }
    for (int k = 0; k < 3; ++k) EXPECT_LT(residual[k].norm(), 1e-9 * (1 + df.norm())) << "root " << k;
  }
}

TEST_P(TorquesOnRobots, StaticPlusInertialIsAll) {
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const Motion mo = makeMotion(m, q0, 0.3);
  const FixedRoot root(m, r.right_foot, poseAtPosture(m, r, r.right_foot, q0));
  const std::vector<LinkPoint> pts = externalPoints(m, r);
  const Eigen::Matrix3Xd f = someForces(static_cast<int>(pts.size()), 0.3);
  Data<double> d(m);
  const int nq = m.nq();
  Eigen::VectorXd all(nq), stat(nq), iner(nq), still(nq);
  Vector6<double> ra, rs, ri;
  forwardKinematics(m, root, d, mo.q(0.5), mo.qd(0.5), mo.qdd(0.5));
  jointTorques(m, root, d, pts, f, all, &ra);
  jointTorques(m, root, d, pts, f, stat, &rs, TorqueTerms::Static);
  jointTorques(m, root, d, pts, f, iner, &ri, TorqueTerms::Inertial);
  EXPECT_LT((stat + iner - all).norm(), 1e-10 * (1 + all.norm()));
  EXPECT_LT((rs + ri - ra).norm(), 1e-10 * (1 + ra.norm()));
  // Static = All at rest (position pass only: velocities / accelerations of a previous call are ignored).
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(nq);
  forwardKinematics(m, root, d, mo.q(0.5), z, z);
  jointTorques(m, root, d, pts, f, still);
  EXPECT_LT((still - stat).norm(), 1e-10 * (1 + still.norm()));
  // Inertial torques scale as 1 / T^2 when the motion is replayed T times slower.
  const double T = 1.7;
  forwardKinematics(m, root, d, mo.q(0.5), Eigen::VectorXd(mo.qd(0.5) / T), Eigen::VectorXd(mo.qdd(0.5) / (T * T)));
  Eigen::VectorXd slow(nq);
  jointTorques(m, root, d, pts, f, slow, nullptr, TorqueTerms::Inertial);
  EXPECT_LT((slow - iner / (T * T)).norm(), 1e-10 * (1 + iner.norm()));
}

TEST_P(TorquesOnRobots, JetTorquesAreTheTaylorExpansion) {
  // On jets from expandOnInterval (a polynomial q) and polynomial forces, the torque jets are the
  // Taylor polynomials of the double torques about t_mid: coefficient 0 equals the double value,
  // and the truncated series matches at tau within the order-(K+1) remainder.
  constexpr int K = 5;
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const FixedRoot root(m, r.right_foot, poseAtPosture(m, r, r.right_foot, q0));
  const std::vector<LinkPoint> pts = externalPoints(m, r);
  const int nq = m.nq(), k = static_cast<int>(pts.size());
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(nq, K + 3);
  c.col(0) = q0;
  for (int i = 0; i < nq; ++i)
    for (int j = 1; j < K + 3; ++j) c(i, j) = 0.4 * std::sin(1.7 * i + j) / j;
  const Eigen::MatrixXd fc = Eigen::MatrixXd::Random(3 * k, 3) * 40;  // forces quadratic in tau
  DataJet<K> dj(m);
  IntervalExpansion<K> e;
  expandOnInterval<K>(m, root, dj, c, {}, e);
  Eigen::Matrix<Jet<K>, 3, Eigen::Dynamic> fj(3, k);
  for (int p = 0; p < k; ++p)
    for (int a = 0; a < 3; ++a) {
      Jet<K> x;
      for (int j = 0; j < 3; ++j) x[j] = fc(3 * p + a, j);
      fj(a, p) = x;
    }
  Eigen::Matrix<Jet<K>, Eigen::Dynamic, 1> tj(nq);
  jointTorques(m, root, dj, pts, fj, tj);
  Data<double> d(m);
  for (double tau : {0.0, 0.005, -0.01}) {
    Eigen::VectorXd q(nq), qd(nq), qdd(nq);
    for (int i = 0; i < nq; ++i) {
      q[i] = qd[i] = qdd[i] = 0.0;
      for (int j = 0; j < K + 3; ++j) {
        q[i] += c(i, j) * std::pow(tau, j);
        if (j >= 1) qd[i] += j * c(i, j) * std::pow(tau, j - 1);
        if (j >= 2) qdd[i] += j * (j - 1) * c(i, j) * std::pow(tau, j - 2);
      }
    }
    Eigen::Matrix3Xd f(3, k);
    for (int p = 0; p < k; ++p)
      for (int a = 0; a < 3; ++a) f(a, p) = fc(3 * p + a, 0) + fc(3 * p + a, 1) * tau + fc(3 * p + a, 2) * tau * tau;
    forwardKinematics(m, root, d, q, qd, qdd);
    Eigen::VectorXd td(nq);
    jointTorques(m, root, d, pts, f, td);
    const double tol = tau == 0.0 ? 1e-10 : 1e-6;  // remainder ~ |tau|^6 x (6th derivative)
    for (int i = 0; i < nq; ++i) EXPECT_NEAR(tj[i].eval(tau), td[i], tol * (1 + std::abs(td[i]))) << i << " tau=" << tau;
  }
}

INSTANTIATE_TEST_SUITE_P(Humanoids, TorquesOnRobots, ::testing::Values(kHrp2, kJvrc1),
                         [](const auto& info) { return info.param.name; });

TEST(JointTorquesErrors, WrongSizes) {
  const Model m = Model::fromUrdfString(armForwardUrdf(Arm{}));
  const FixedRoot root(m, "base", Eigen::Isometry3d::Identity());
  Data<double> d(m);
  forwardKinematics(m, root, d, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2));
  Eigen::VectorXd tau3(3), tau2(2);
  const std::vector<LinkPoint> pts{m.linkPoint("link2", Eigen::Vector3d::Zero())};
  EXPECT_THROW(jointTorques(m, root, d, pts, Eigen::Matrix3Xd(3, 1), tau3), NumericError);
  EXPECT_THROW(jointTorques(m, root, d, pts, Eigen::Matrix3Xd(3, 2), tau2), NumericError);
  EXPECT_NO_THROW(jointTorques(m, root, d, pts, Eigen::Matrix3Xd::Zero(3, 1), tau2));
}

}  // namespace
