// Closed-form references: a pendulum and the textbook planar two-link arm (Spong, "Robot
// Modeling and Control", sec. 7.4 "planar elbow manipulator"). d_f is the wrench the environment
// must apply at the fixed base (= minus the reaction the robot exerts on it).
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "contacto/model/dynamics.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"

using namespace contacto;

namespace {

// The closed forms' own gravity (independent of the code under test); the model must use the same
// (checked in the first test: Model::gravity() == (0, 0, -kG)).
constexpr double kG = 9.81;

// Pendulum: pivot at world (px, py, pz) via a fixed joint, revolute about +y, bob of mass m at
// distance l below the pivot, with a small sphere inertia k about its centre.
std::string pendulumUrdf(double m, double l, double k, const Eigen::Vector3d& pivot) {
  return R"(<?xml version="1.0"?>
<robot name="pendulum">
  <link name="world"/>
  <link name="pivot"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="pivot"/>
    <origin xyz=")" + std::to_string(pivot.x()) + " " + std::to_string(pivot.y()) + " " + std::to_string(pivot.z()) + R"(" rpy="0 0 0"/>
  </joint>
  <link name="bob">
    <inertial>
      <origin xyz="0 0 )" + std::to_string(-l) + R"(" rpy="0.3 -0.2 0.7"/>
      <mass value=")" + std::to_string(m) + R"("/>
      <inertia ixx=")" + std::to_string(k) + R"(" ixy="0" ixz="0" iyy=")" + std::to_string(k) + R"(" iyz="0" izz=")" + std::to_string(k) + R"("/>
    </inertial>
  </link>
  <joint name="swing" type="continuous">
    <parent link="pivot"/><child link="bob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>)";
}

}  // namespace

TEST(ClosedForm, PendulumWrench) {
  const double m = 2.5, l = 0.7, k = 0.01;
  const Eigen::Vector3d pivot(0.3, -0.2, 1.1);
  const Model model = Model::fromUrdfString(pendulumUrdf(m, l, k, pivot), "pendulum");
  ASSERT_EQ(model.nq(), 1);
  EXPECT_NEAR(model.totalMass(), m, 1e-12);
  EXPECT_EQ(model.gravity(), Eigen::Vector3d(0.0, 0.0, -kG));
  const FixedRoot root(model, "world", Eigen::Isometry3d::Identity());
  Data<double> data(model);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(1), qd(1), qdd(1);
    q << u(rng);
    qd << u(rng);
    qdd << u(rng);
    const double th = q[0], w = qd[0], a = qdd[0], s = std::sin(th), c = std::cos(th);
    const Vector6<double> df = newtonEulerWrench(model, root, data, q, qd, qdd);
    // Rotation about +y by th takes (0, 0, -l) to (-l s, 0, -l c).
    const Eigen::Vector3d acc(-l * (c * a - s * w * w), 0.0, l * (s * a + c * w * w));
    const Eigen::Vector3d F = m * (acc + Eigen::Vector3d(0, 0, kG));
    // Textbook: torque about the pivot = (I_c + m l^2) th'' + m g l sin(th), about +y.
    const Eigen::Vector3d M_pivot(0.0, (k + m * l * l) * a + m * kG * l * s, 0.0);
    const Eigen::Vector3d M_O = M_pivot + pivot.cross(F);  // moments moved to the world origin
    EXPECT_NEAR((df.head<3>() - F).norm(), 0.0, 1e-10) << "trial " << trial;
    EXPECT_NEAR((df.tail<3>() - M_O).norm(), 0.0, 1e-10) << "trial " << trial;
  }
}

namespace {

// Planar elbow arm in the world x-z plane; axes -y so that positive angles turn x towards +z
// (the textbook's counter-clockwise angles, gravity along -z).
std::string twoLinkUrdf(double m1, double m2, double l1, double lc1, double lc2, double I1, double I2) {
  auto s = [](double v) { return std::to_string(v); };
  return R"(<robot name="arm">
  <link name="base"/>
  <link name="link1">
    <inertial><origin xyz=")" + s(lc1) + R"( 0 0"/><mass value=")" + s(m1) + R"("/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy=")" + s(I1) + R"(" iyz="0" izz="0.03"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz=")" + s(lc2) + R"( 0 0"/><mass value=")" + s(m2) + R"("/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy=")" + s(I2) + R"(" iyz="0" izz="0.015"/></inertial>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="link1"/><axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="4"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz=")" + s(l1) + R"( 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="30" velocity="5"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="link2"/><child link="tip"/><origin xyz="0.5 0 0"/>
  </joint>
</robot>)";
}

}  // namespace

TEST(ClosedForm, TwoLinkArmTextbookDynamics) {
  const double m1 = 1.3, m2 = 0.9, l1 = 0.6, lc1 = 0.27, lc2 = 0.22, I1 = 0.045, I2 = 0.021;
  const Model model = Model::fromUrdfString(twoLinkUrdf(m1, m2, l1, lc1, lc2, I1, I2), "arm");
  ASSERT_EQ(model.nq(), 2);
  EXPECT_EQ(model.nbodies(), 3u);  // tip merged into link2
  EXPECT_DOUBLE_EQ(model.upperLimits()[1], 3.0);
  EXPECT_DOUBLE_EQ(model.effortLimits()[0], 50.0);
  const FixedRoot base_root(model, "base", Eigen::Isometry3d::Identity());
  Data<double> data(model);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Vector2d q(u(rng), u(rng)), qd(u(rng), u(rng)), qdd(u(rng), u(rng));
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    const double d11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I1 + I2;
    const double d12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2;
    const double h = -m2 * l1 * lc2 * s2;
    const double phi1 = (m1 * lc1 + m2 * l1) * kG * c1 + m2 * lc2 * kG * c12;
    const double tau1 = d11 * qdd[0] + d12 * qdd[1] + h * (2 * qd[0] * qd[1] + qd[1] * qd[1]) + phi1;
    // CoM accelerations: e(phi)'' = phi'' e_perp(phi) - phi'^2 e(phi).
    auto e = [](double p) { return Eigen::Vector2d(std::cos(p), std::sin(p)); };
    auto ep = [](double p) { return Eigen::Vector2d(-std::sin(p), std::cos(p)); };
    const double p12 = q[0] + q[1], w12 = qd[0] + qd[1], a12 = qdd[0] + qdd[1];
    const Eigen::Vector2d acc1 = lc1 * (qdd[0] * ep(q[0]) - qd[0] * qd[0] * e(q[0]));
    const Eigen::Vector2d acc2 = l1 * (qdd[0] * ep(q[0]) - qd[0] * qd[0] * e(q[0])) + lc2 * (a12 * ep(p12) - w12 * w12 * e(p12));
    const Eigen::Vector2d F = m1 * acc1 + m2 * acc2 + Eigen::Vector2d(0, (m1 + m2) * kG);

    const Vector6<double> df = newtonEulerWrench(model, base_root, data, q, qd, qdd);
    EXPECT_NEAR(df[0], F[0], 1e-10);
    EXPECT_NEAR(df[1], 0.0, 1e-12);
    EXPECT_NEAR(df[2], F[1], 1e-10);
    EXPECT_NEAR(-df[4], tau1, 1e-10) << "trial " << trial;  // moment about the -y joint axis
    EXPECT_NEAR(df[3], 0.0, 1e-10);
    EXPECT_NEAR(df[5], 0.0, 1e-10);

    // Same motion with the tip as the fixed root (placed where the base-rooted FK puts it): the
    // whole chain is traversed backwards, and every world quantity must agree.
    forwardKinematics(model, base_root, data, q);
    const Pose<double> tip = framePose(model, data, model.linkIndex("tip"));
    const FixedRoot tip_root(model, "tip", toIsometry(tip));
    Data<double> data2(model);
    forwardKinematics(model, tip_root, data2, q);
    const Pose<double> base2 = framePose(model, data2, model.linkIndex("base"));
    EXPECT_NEAR((base2.translation).norm(), 0.0, 1e-12);
    EXPECT_NEAR((base2.rotation - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  }
}
