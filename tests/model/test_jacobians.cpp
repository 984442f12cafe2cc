// Contact Jacobians against finite differences: joint Jacobians of points/frames (d p / d q) and
// the free-flyer rows A(p) = [I; [p]_x] (a rigid motion of the whole robot moves p by v + w x p).
#include <gtest/gtest.h>

#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/model/wrench_map.hpp"
#include "testing/data.hpp"
#include "testing/finite_difference.hpp"

using namespace contacto;
using contacto::testing::robotFile;

namespace {
Eigen::Vector3d logRotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}
}  // namespace

TEST(Jacobians, FrameJacobianMatchesFiniteDifferences) {
  for (const auto& [robot, urdf, foot, hand] :
       {std::tuple<std::string, std::string, std::string, std::string>{"hrp2", "hrp2.urdf", "RLEG_LINK5", "LARM_LINK6"},
        {"jvrc1", "jvrc1.urdf", "L_ANKLE_P_S", "R_LTHUMB_S"}}) {
    const Model m = Model::fromUrdfFile(robotFile(robot, urdf));
    const Eigen::VectorXd q0 = loadPosture(m, robotFile(robot, "halfsitting.yaml")) + 0.2 * Eigen::VectorXd::Random(m.nq());
    const FixedRoot root(m, foot, Eigen::Isometry3d::Identity());
    Data<double> d(m);
    const Eigen::Vector3d local(0.05, -0.02, 0.1);
    const std::size_t link = m.linkIndex(hand);
    for (const std::size_t l : {link, m.linkIndex(m.urdfRootLink())}) {
      forwardKinematics(m, root, d, q0);
      Eigen::MatrixXd J(6, m.nq());
      frameJacobian(m, root, d, l, local, J);
      const Pose<double> P0 = framePose(m, d, l);
      auto pos = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
        Data<double> dd(m);
        forwardKinematics(m, root, dd, q);
        Eigen::VectorXd r(6);
        const Pose<double> P = framePose(m, dd, l);
        r.head<3>() = pointPosition(m, dd, LinkPoint{l, local});
        r.tail<3>() = logRotation(P.rotation * P0.rotation.transpose());  // world-frame rotation increment
        return r;
      };
      const Eigen::MatrixXd Jfd = contacto::testing::centralJacobian(pos, q0, 1e-6);
      EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-7) << robot << " " << m.linkName(l);
    }
  }
}

TEST(Jacobians, FreeFlyerRowsMatchRigidMotionOfTheRoot) {
  // Moving the root's world pose by a small twist (v, w) (about the world origin) moves every
  // point p by A(p)^T [v; w] = v + w x p.
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << 0.1, 0.2, 0.0;
  const LinkPoint pt = m.linkPoint("LARM_LINK6", Eigen::Vector3d(0.01, 0.02, -0.1));
  auto world_point = [&](const Eigen::VectorXd& twist) -> Eigen::VectorXd {
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    if (twist.tail<3>().norm() > 0)
      M.linear() = Eigen::AngleAxisd(twist.tail<3>().norm(), twist.tail<3>().normalized()).toRotationMatrix();
    M.translation() = twist.head<3>();
    const FixedRoot root(m, "RLEG_LINK5", M * X);
    Data<double> d(m);
    forwardKinematics(m, root, d, q);
    return pointPosition(m, d, pt);
  };
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  const Eigen::Vector3d p = world_point(zero);
  const Eigen::MatrixXd Jfd = contacto::testing::centralJacobian(world_point, zero, 1e-6);
  const Eigen::Matrix<double, 6, 3> A = wrenchMap<double>(p);
  EXPECT_LT((A.transpose() - Jfd).cwiseAbs().maxCoeff(), 1e-8);
  // wrenchMap gives [f; p x f]; writeWrenchMap fills a block identically.
  const Eigen::Vector3d f(1.0, -2.0, 3.0);
  EXPECT_LT((A * f - (Eigen::Matrix<double, 6, 1>() << f, p.cross(f)).finished()).norm(), 1e-14);
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(6, 9);
  writeWrenchMap(p, big.middleCols<3>(3));
  EXPECT_EQ((big.middleCols<3>(3) - A).norm(), 0.0);
  EXPECT_EQ(big.leftCols<3>().norm() + big.rightCols<3>().norm(), 0.0);
}
