// Shipped robots vs. the figures in data/robots/*/SOURCE.md (mass, CoM, soles at half-sitting).
#include <gtest/gtest.h>

#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "testing/data.hpp"

using namespace contacto;
using contacto::testing::robotFile;

namespace {
Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, z;
  return T;
}
}  // namespace

TEST(Robots, Hrp2MassCounts) {
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  EXPECT_EQ(m.nq(), 30);
  EXPECT_EQ(m.nlinks(), 31u);
  EXPECT_EQ(m.nbodies(), 31u);
  EXPECT_EQ(m.urdfRootLink(), "BODY");
  EXPECT_NEAR(m.totalMass(), 56.037, 5e-4);
  EXPECT_EQ(m.jointNames().front(), "RLEG_JOINT0");  // URDF document order
}

TEST(Robots, Hrp2HalfSittingComAndSoles) {
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  const FixedRoot root(m, "BODY", translation(0, 0, 0.648702));
  Data<double> d(m);
  forwardKinematics(m, root, d, q);
  const Eigen::Vector3d c = centerOfMass(m, d);
  EXPECT_NEAR(c.x(), 0.013, 5e-4 + 1e-9);
  EXPECT_NEAR(c.y(), 0.002, 5e-4 + 1e-9);
  EXPECT_NEAR(c.z(), 0.809, 5e-4 + 1e-9);
  for (const char* foot : {"RLEG_LINK5", "LLEG_LINK5"}) {
    for (double x : {-0.1, 0.13})
      for (double y : {-0.075, 0.075}) {
        const Eigen::Vector3d p = pointPosition(m, d, m.linkPoint(foot, Eigen::Vector3d(x, y, -0.105)));
        EXPECT_NEAR(p.z(), 0.0, 1e-5) << foot;
      }
  }
}

TEST(Robots, Jvrc1MassCountsCom) {
  const Model m = Model::fromUrdfFile(robotFile("jvrc1", "jvrc1.urdf"));
  EXPECT_EQ(m.nq(), 34);
  EXPECT_EQ(m.nlinks(), 60u);
  EXPECT_EQ(m.joints().size(), 59u);
  EXPECT_EQ(m.urdfRootLink(), "base_link");
  EXPECT_NEAR(m.totalMass(), 62.400, 5e-4);
  const Eigen::VectorXd q = loadPosture(m, robotFile("jvrc1", "halfsitting.yaml"));
  const FixedRoot root(m, "base_link", translation(0, 0, 0.8275));
  Data<double> d(m);
  forwardKinematics(m, root, d, q);
  const Eigen::Vector3d c = centerOfMass(m, d);
  EXPECT_NEAR(c.x(), 0.055, 5e-4 + 1e-9);
  EXPECT_NEAR(c.y(), 0.001, 5e-4 + 1e-9);
  EXPECT_NEAR(c.z(), 0.863, 5e-4 + 1e-9);
  // SOURCE.md: the 8 sole corners lie between -0.8 mm and +2.7 mm from z = 0.
  for (const char* foot : {"R_ANKLE_P_S", "L_ANKLE_P_S"})
    for (double x : {-0.0696896690875292, 0.130310330912471})
      for (double y : {-0.0412167505919933, 0.0387832494080067}) {
        const Eigen::Vector3d p = pointPosition(m, d, m.linkPoint(foot, Eigen::Vector3d(x, y, -0.107735894620419)));
        EXPECT_GT(p.z(), -0.0009) << foot;
        EXPECT_LT(p.z(), 0.0028) << foot;
      }
}

TEST(Robots, Hrp2RootedAtTheRightSole) {
  // The right sole's half-sitting pose from the base pose, then the base back from the sole.
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  const Eigen::Isometry3d foot = linkPoseFromBase(m, m.linkIndex("RLEG_LINK5"), translation(0, 0, 0.648702), q);
  EXPECT_NEAR(foot.translation().z(), 0.105, 1e-6);  // ankle above the flat sole
  EXPECT_LT((foot.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  const FixedRoot root(m, "RLEG_LINK5", foot);
  Data<double> d(m);
  forwardKinematics(m, root, d, q);
  const Pose<double> base = urdfRootPose(m, d);
  EXPECT_LT((base.translation - Eigen::Vector3d(0, 0, 0.648702)).norm(), 1e-12);
  EXPECT_LT((base.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(centerOfMass(m, d).z(), 0.809, 5e-4);
}
