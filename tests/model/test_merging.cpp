// Fixed-joint merging and inertial frames: a model whose fixed joints are turned into revolute
// joints held at 0 (no merging at all) must give the same world quantities; an inertia given in a
// rotated <inertial> frame equals the same inertia pre-rotated by hand (R I R^T) with rpy = 0;
// prismatic joints against the closed form.
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "contacto/model/dynamics.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "testing/data.hpp"

using namespace contacto;

namespace {

std::string inertiaXml(const Eigen::Matrix3d& I) {
  auto s = [](double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
  };
  return "<inertia ixx=\"" + s(I(0, 0)) + "\" ixy=\"" + s(I(0, 1)) + "\" ixz=\"" + s(I(0, 2)) + "\" iyy=\"" +
         s(I(1, 1)) + "\" iyz=\"" + s(I(1, 2)) + "\" izz=\"" + s(I(2, 2)) + "\"/>";
}

// Principal moments about 0.050, 0.034, 0.025 kg m^2: a rigid body's (each <= the sum of the others).
const Eigen::Matrix3d kIb = (Eigen::Matrix3d() << 0.05, 0.004, -0.002, 0.004, 0.035, 0.001, -0.002, 0.001, 0.025).finished();

// A -(revolute j0)- B -(fixed, rotated origin)- C -(revolute j1)- D, all with mass.
std::string chain(const std::string& c_rpy, const Eigen::Matrix3d& Ic) {
  return R"(<robot name="chain">
  <link name="A"><inertial><origin xyz="0.01 0.02 0.03"/><mass value="2"/>)" + inertiaXml(kIb) + R"(</inertial></link>
  <link name="B"><inertial><origin xyz="0.1 -0.05 0.2" rpy="0.2 0.1 -0.3"/><mass value="1.5"/>)" + inertiaXml(kIb) + R"(</inertial></link>
  <link name="C"><inertial><origin xyz="0.05 0.02 -0.1" rpy=")" + c_rpy + R"("/><mass value="0.8"/>)" + inertiaXml(Ic) + R"(</inertial></link>
  <link name="D"><inertial><origin xyz="0 0.1 0"/><mass value="0.5"/>)" + inertiaXml(0.5 * kIb) + R"(</inertial></link>
  <joint name="j0" type="revolute"><parent link="A"/><child link="B"/><origin xyz="0 0 0.3" rpy="0.1 0 0"/>
    <axis xyz="0 1 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="weld" type="fixed"><parent link="B"/><child link="C"/><origin xyz="0.2 0.1 0.4" rpy="0.5 -0.4 1.1"/></joint>
  <joint name="j1" type="revolute"><parent link="C"/><child link="D"/><origin xyz="0 0.3 0"/>
    <axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>)";
}

/// Every fixed joint becomes a revolute joint (axis z) that the tests hold at 0.
std::string unlockFixedJoints(const std::string& xml) {
  return std::regex_replace(xml, std::regex("type=\"fixed\"\\s*>"),
                            "type=\"revolute\"><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>");
}

/// q of `unlocked` from q of `merged` (same joint names; extra joints at 0).
Eigen::VectorXd mapQ(const Model& merged, const Model& unlocked, const Eigen::VectorXd& q) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(unlocked.nq());
  for (int i = 0; i < merged.nq(); ++i) r[unlocked.jointIndex(merged.jointNames()[i])] = q[i];
  return r;
}

void expectSameWorld(const Model& a, const Model& b, const std::string& root_link, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, -1, 0.5).normalized()).toRotationMatrix();
  X.translation() << 0.1, 0.2, 0.3;
  const FixedRoot ra(a, root_link, X), rb(b, root_link, X);
  Data<double> da(a), db(b);
  const Vector6<double> fa = newtonEulerWrench(a, ra, da, q, qd, qdd);
  const Vector6<double> fb = newtonEulerWrench(b, rb, db, mapQ(a, b, q), mapQ(a, b, qd), mapQ(a, b, qdd));
  EXPECT_LT((fa - fb).norm(), 1e-10 * (1 + fa.norm())) << fa.transpose() << "\n" << fb.transpose();
  EXPECT_LT((centerOfMass(a, da) - centerOfMass(b, db)).norm(), 1e-12);
  for (std::size_t l = 0; l < a.nlinks(); ++l) {
    const Pose<double> pa = framePose(a, da, l), pb = framePose(b, db, b.linkIndex(a.linkName(l)));
    EXPECT_LT((pa.translation - pb.translation).norm(), 1e-12) << a.linkName(l);
    EXPECT_LT((pa.rotation - pb.rotation).norm(), 1e-12) << a.linkName(l);
  }
}

}  // namespace

TEST(Merging, FixedJointsLumpedLikeUnmergedBodies) {
  const std::string xml = chain("0.3 0.7 -0.2", kIb);
  const Model merged = Model::fromUrdfString(xml, "chain");
  const Model unlocked = Model::fromUrdfString(unlockFixedJoints(xml), "chain-unlocked");
  ASSERT_EQ(merged.nbodies(), 3u);
  ASSERT_EQ(unlocked.nbodies(), 4u);
  EXPECT_NEAR(merged.totalMass(), 4.8, 1e-12);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q(2), qd(2), qdd(2);
    q << u(rng), u(rng);
    qd << u(rng), u(rng);
    qdd << u(rng), u(rng);
    for (const char* root : {"A", "C", "D"}) expectSameWorld(merged, unlocked, root, q, qd, qdd);
  }
}

TEST(Merging, Jvrc1SensorFramesAndWaist) {
  const std::string path = contacto::testing::robotFile("jvrc1", "jvrc1.urdf");
  const Model merged = Model::fromUrdfFile(path);
  std::ifstream in(path);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Model unlocked = Model::fromUrdfString(unlockFixedJoints(xml), "jvrc1-unlocked");
  ASSERT_EQ(unlocked.nq(), merged.nq() + 15);
  EXPECT_LT(merged.nbodies(), unlocked.nbodies());
  const Eigen::VectorXd q0 = loadPosture(merged, contacto::testing::robotFile("jvrc1", "halfsitting.yaml"));
  const Eigen::VectorXd q = q0 + 0.3 * Eigen::VectorXd::Random(merged.nq());
  const Eigen::VectorXd qd = Eigen::VectorXd::Random(merged.nq()), qdd = Eigen::VectorXd::Random(merged.nq());
  for (const char* root : {"R_ANKLE_P_S", "rcamera", "base_link"}) expectSameWorld(merged, unlocked, root, q, qd, qdd);
}

TEST(Merging, InertialFrameRotation) {
  // URDF rpy = fixed-axis roll (x), pitch (y), yaw (z): R = Rz(yaw) Ry(pitch) Rx(roll).
  const double r = 0.3, p = 0.7, y = -0.2;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Model rotated = Model::fromUrdfString(chain("0.3 0.7 -0.2", kIb), "rotated");
  const Model by_hand = Model::fromUrdfString(chain("0 0 0", R * kIb * R.transpose()), "by-hand");
  const Model wrong = Model::fromUrdfString(chain("0 0 0", kIb), "unrotated");
  Eigen::VectorXd q(2), qd(2), qdd(2);
  q << 0.4, -0.8;
  qd << 1.1, 0.7;
  qdd << -0.5, 2.0;
  expectSameWorld(rotated, by_hand, "A", q, qd, qdd);
  // And the rotation matters (the test can fail): ignoring it changes d_f.
  const FixedRoot ra(rotated, "A", Eigen::Isometry3d::Identity()), rw(wrong, "A", Eigen::Isometry3d::Identity());
  Data<double> da(rotated), dw(wrong);
  EXPECT_GT((newtonEulerWrench(rotated, ra, da, q, qd, qdd) - newtonEulerWrench(wrong, rw, dw, q, qd, qdd)).norm(), 1e-4);
}

TEST(ClosedForm, PrismaticSliderOnARotatingArm) {
  // Base rotates about z (angle a); a slider of mass m moves along the arm's x axis at distance s.
  // Point-mass closed form: c = s (cos a, sin a, h).
  const double m = 1.7, h = 0.2;
  const std::string xml = R"(<robot name="slider">
  <link name="base"/><link name="arm"/>
  <link name="slide"><inertial><mass value="1.7"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial></link>
  <joint name="turn" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
  <joint name="extend" type="prismatic"><parent link="arm"/><child link="slide"/><origin xyz="0 0 0.2"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1" effort="10" velocity="1"/></joint>
</robot>)";
  const Model model = Model::fromUrdfString(xml, "slider");
  EXPECT_TRUE(std::isinf(model.upperLimits()[0]));
  EXPECT_DOUBLE_EQ(model.upperLimits()[1], 1.0);
  Eigen::VectorXd q(2), qd(2), qdd(2);
  q << 0.6, 0.4;
  qd << 1.3, -0.7;
  qdd << 0.9, 2.1;
  const double a = q[0], ad = qd[0], add = qdd[0], s = q[1], sd = qd[1], sdd = qdd[1];
  const Eigen::Vector3d e(std::cos(a), std::sin(a), 0), ep(-std::sin(a), std::cos(a), 0);
  const Eigen::Vector3d c = s * e + Eigen::Vector3d(0, 0, h);
  const Eigen::Vector3d acc = (sdd - s * ad * ad) * e + (2 * sd * ad + s * add) * ep;
  const Eigen::Vector3d F = m * (acc - model.gravity());
  const Eigen::Vector3d M = c.cross(F) + Eigen::Vector3d(0, 0, 2e-6 * add);  // tiny izz (+ ixx about z after turn)
  {
    const FixedRoot fr(model, "base", Eigen::Isometry3d::Identity());
    Data<double> d(model);
    forwardKinematics(model, fr, d, q, qd, qdd);
    const Vector6<double> df = newtonEulerWrench(model, d);
    EXPECT_LT((df.head<3>() - F).norm(), 1e-10) << df.transpose() << "\n" << F.transpose();
    EXPECT_LT((df.tail<3>() - M).norm(), 1e-5);  // up to the 1e-6 inertia
    // With the slide as root (placed where the base-rooted FK puts it), the prismatic joint is
    // traversed backwards: the base comes back to the identity; the only mass is now fixed, so
    // d_f is the static [-m g; c x (-m g)].
    const FixedRoot sr(model, "slide", toIsometry(framePose(model, d, model.linkIndex("slide"))));
    Data<double> d2(model);
    forwardKinematics(model, sr, d2, q, qd, qdd);
    const Pose<double> base = framePose(model, d2, model.linkIndex("base"));
    EXPECT_LT(base.translation.norm(), 1e-12);
    EXPECT_LT((base.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    const Vector6<double> ds = newtonEulerWrench(model, d2);
    EXPECT_LT((ds.head<3>() + m * model.gravity()).norm(), 1e-12);
    EXPECT_LT((ds.tail<3>() - c.cross(Eigen::Vector3d(-m * model.gravity()))).norm(), 1e-10);
  }
}
