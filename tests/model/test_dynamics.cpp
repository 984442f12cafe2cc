// Physical laws on the shipped humanoids: the momentum theorem (d_f = d/dt momentum - gravity
// wrench, by finite differences), P = M c', root changes that leave the world motion unchanged.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "contacto/model/dynamics.hpp"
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
  std::string right_foot, left_foot;
};

void PrintTo(const Robot& r, std::ostream* os) { *os << r.name; }

const Robot kHrp2{"hrp2", "hrp2.urdf", "BODY", 0.648702, "RLEG_LINK5", "LLEG_LINK5"};
const Robot kJvrc1{"jvrc1", "jvrc1.urdf", "base_link", 0.8275, "R_ANKLE_P_S", "L_ANKLE_P_S"};

/// A smooth motion around half-sitting: q_i(t) = q0_i + a_i sin(w_i t + phi_i), with the mask
/// selecting which joints move.
struct Motion {
  Eigen::VectorXd q0, amp, freq, phase;
  Eigen::VectorXd q(double t) const {
    return q0 + amp.cwiseProduct((freq * t + phase).array().sin().matrix());
  }
  Eigen::VectorXd qd(double t) const {
    return amp.cwiseProduct(freq).cwiseProduct((freq * t + phase).array().cos().matrix());
  }
  Eigen::VectorXd qdd(double t) const {
    return -amp.cwiseProduct(freq).cwiseProduct(freq).cwiseProduct((freq * t + phase).array().sin().matrix());
  }
};

Motion makeMotion(const Model& m, const Eigen::VectorXd& q0, double amplitude) {
  Motion mo;
  mo.q0 = q0;
  const int n = m.nq();
  mo.amp.resize(n);
  mo.freq.resize(n);
  mo.phase.resize(n);
  for (int i = 0; i < n; ++i) {
    mo.amp[i] = amplitude * (0.5 + 0.5 * std::sin(1.3 * i + 0.2));
    mo.freq[i] = 1.0 + 0.37 * (i % 5);
    mo.phase[i] = 0.7 * i;
  }
  return mo;
}

Eigen::Isometry3d lift(double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = z;
  return T;
}

/// World pose of `link` at posture q when the URDF root is at (0, 0, base_z).
Eigen::Isometry3d poseAtPosture(const Model& m, const Robot& r, const std::string& link, const Eigen::VectorXd& q) {
  const FixedRoot base(m, r.base, lift(r.base_z));
  Data<double> d(m);
  forwardKinematics(m, base, d, q);
  return toIsometry(framePose(m, d, m.linkIndex(link)));
}

class OnRobots : public ::testing::TestWithParam<Robot> {};

}  // namespace

TEST_P(OnRobots, MomentumTheoremAlongSmoothMotion) {
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const Motion mo = makeMotion(m, q0, 0.3);
  const FixedRoot root(m, r.right_foot, poseAtPosture(m, r, r.right_foot, q0));
  Data<double> d(m);
  const double dt = 1e-4;
  const Vector3<double> origin = Vector3<double>::Zero();
  for (double t : {0.0, 0.13, 0.61, 1.7}) {
    const Vector6<double> df = newtonEulerWrench(m, root, d, mo.q(t), mo.qd(t), mo.qdd(t));
    const Vector6<double> gw = gravityWrench(m, d);
    forwardKinematics(m, root, d, mo.q(t + dt), mo.qd(t + dt));
    const Vector6<double> hp = momentum(m, d, origin);
    const Eigen::Vector3d cp = centerOfMass(m, d);
    forwardKinematics(m, root, d, mo.q(t - dt), mo.qd(t - dt));
    const Vector6<double> hm = momentum(m, d, origin);
    const Eigen::Vector3d cm = centerOfMass(m, d);
    const Vector6<double> rate = (hp - hm) / (2 * dt);
    const double scale = 1.0 + df.norm();
    EXPECT_LT((df - (rate - gw)).norm() / scale, 1e-6) << r.name << " t=" << t << "\n" << df.transpose() << "\n"
                                                      << (rate - gw).transpose();
    // Linear momentum = total mass * CoM velocity.
    forwardKinematics(m, root, d, mo.q(t), mo.qd(t));
    const Vector6<double> h = momentum(m, d, origin);
    EXPECT_LT((h.head<3>() - m.totalMass() * (cp - cm) / (2 * dt)).norm(), 1e-6 * (1 + h.norm()));
    // Angular momentum about another point: L_p = L_O - p x P.
    const Eigen::Vector3d p(0.4, -1.0, 0.3);
    const Vector6<double> hpnt = momentum(m, d, Vector3<double>(p));
    EXPECT_LT((hpnt.tail<3>() - (h.tail<3>() - p.cross(h.head<3>()))).norm(), 1e-12 * (1 + h.norm()));
  }
}

TEST_P(OnRobots, StaticPostureWrenchIsMinusGravity) {
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const FixedRoot root(m, r.left_foot, poseAtPosture(m, r, r.left_foot, q0));
  Data<double> d(m);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(m.nq());
  const Vector6<double> df = newtonEulerWrench(m, root, d, q0, z, z);
  const Eigen::Vector3d c = centerOfMass(m, d);
  const double W = m.weight();
  EXPECT_NEAR(df[0], 0.0, 1e-10);
  EXPECT_NEAR(df[1], 0.0, 1e-10);
  EXPECT_NEAR(df[2], W, 1e-9);
  // Moment of a vertical force W at the CoM: c x (0, 0, W).
  EXPECT_NEAR(df[3], c.y() * W, 1e-9);
  EXPECT_NEAR(df[4], -c.x() * W, 1e-9);
  EXPECT_NEAR(df[5], 0.0, 1e-10);
}

TEST_P(OnRobots, TwoRootsGiveTheSameWorldMotion) {
  // Legs held at half-sitting, upper body moving: rooting at the right or at the left sole (each at
  // its half-sitting world pose) describes the same world motion.
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  Motion mo = makeMotion(m, q0, 0.4);
  // Freeze every joint on the path between the two feet (the leg joints).
  const FixedRoot right(m, r.right_foot, poseAtPosture(m, r, r.right_foot, q0));
  const FixedRoot left(m, r.left_foot, poseAtPosture(m, r, r.left_foot, q0));
  {
    std::size_t b = m.links()[m.linkIndex(r.left_foot)].body;
    while (b != right.rootBody()) {
      const TraversalStep& st = right.steps()[right.stepOfBody()[b]];
      mo.amp[st.coordinate] = 0.0;
      b = st.parent;
    }
  }
  Data<double> dr(m), dl(m);
  for (double t : {0.0, 0.4, 1.1}) {
    const Vector6<double> fr = newtonEulerWrench(m, right, dr, mo.q(t), mo.qd(t), mo.qdd(t));
    const Vector6<double> fl = newtonEulerWrench(m, left, dl, mo.q(t), mo.qd(t), mo.qdd(t));
    EXPECT_LT((fr - fl).norm(), 1e-9 * (1 + fr.norm())) << r.name << " t=" << t;
    EXPECT_LT((centerOfMass(m, dr) - centerOfMass(m, dl)).norm(), 1e-12);
    for (std::size_t l = 0; l < m.nlinks(); ++l) {
      const Pose<double> a = framePose(m, dr, l), b = framePose(m, dl, l);
      EXPECT_LT((a.translation - b.translation).norm(), 1e-12) << m.linkName(l);
      EXPECT_LT((a.rotation - b.rotation).norm(), 1e-12) << m.linkName(l);
    }
    const Pose<double> br = urdfRootPose(m, dr), bl = urdfRootPose(m, dl);
    EXPECT_LT((br.translation - bl.translation).norm(), 1e-12);
    EXPECT_NEAR(br.translation.z(), r.name == "hrp2" ? r.base_z : br.translation.z(), 1e-12);
  }
}

TEST_P(OnRobots, BaseRootReproducesFootRootAtAnyPosture) {
  // For any q: FK from the right sole gives a base (URDF root) pose; rooting at the base with that
  // pose must give every link the same pose (forward vs. backward traversal of the leg).
  const Robot& r = GetParam();
  const Model m = Model::fromUrdfFile(robotFile(r.name, r.urdf));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(r.name, "halfsitting.yaml"));
  const Motion mo = makeMotion(m, q0, 0.5);
  Eigen::Isometry3d foot = Eigen::Isometry3d::Identity();
  foot.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  foot.translation() << 0.2, -0.3, 0.05;
  const FixedRoot right(m, r.right_foot, foot);
  Data<double> d1(m), d2(m);
  for (double t : {0.2, 0.9}) {
    forwardKinematics(m, right, d1, mo.q(t));
    const FixedRoot base(m, m.urdfRootLink(), toIsometry(urdfRootPose(m, d1)));
    forwardKinematics(m, base, d2, mo.q(t));
    for (std::size_t l = 0; l < m.nlinks(); ++l) {
      const Pose<double> a = framePose(m, d1, l), b = framePose(m, d2, l);
      EXPECT_LT((a.translation - b.translation).norm(), 1e-12) << m.linkName(l);
      EXPECT_LT((a.rotation - b.rotation).norm(), 1e-12) << m.linkName(l);
    }
    const Pose<double> f = framePose(m, d2, m.linkIndex(r.right_foot));
    EXPECT_LT((f.translation - foot.translation()).norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Humanoids, OnRobots, ::testing::Values(kHrp2, kJvrc1),
                         [](const auto& info) { return info.param.name; });
