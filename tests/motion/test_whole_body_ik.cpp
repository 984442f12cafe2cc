// Whole-body IK on the shipped robots: Jacobians against finite differences, reachable targets
// met (checked by an independent forward-kinematics evaluation), unreachable ones reported.
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/motion/whole_body_ik.hpp"
#include "robot_fixture.hpp"
#include "testing/finite_difference.hpp"

using namespace contacto;
using contacto::motion_testing::RobotSetup;

namespace {

class WholeBodyIkTest : public ::testing::TestWithParam<std::string> {};

Eigen::Vector3d comAt(const Model& m, const FixedRoot& root, const Eigen::VectorXd& q) {
  Data<double> d(m);
  forwardKinematics(m, root, d, q);
  return centerOfMass(m, d);
}

Eigen::Isometry3d linkAt(const Model& m, const FixedRoot& root, const Eigen::VectorXd& q, const std::string& link) {
  Data<double> d(m);
  forwardKinematics(m, root, d, q);
  return toIsometry(framePose(m, d, m.linkIndex(link)));
}

double angleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

void expectWithinLimits(const Model& m, const Eigen::VectorXd& q) {
  for (int j = 0; j < m.nq(); ++j) {
    EXPECT_GE(q[j], m.lowerLimits()[j]) << m.jointNames()[j];
    EXPECT_LE(q[j], m.upperLimits()[j]) << m.jointNames()[j];
  }
}

}  // namespace

TEST_P(WholeBodyIkTest, CenterOfMassJacobianMatchesFiniteDifferences) {
  const RobotSetup r(GetParam());
  const FixedRoot root(r.model, r.info.right_sole, r.right_sole_pose);
  Eigen::VectorXd q = r.half_sitting;
  q += 0.1 * Eigen::VectorXd::Random(r.model.nq());
  Data<double> d(r.model);
  forwardKinematics(r.model, root, d, q);
  Eigen::MatrixXd J(3, r.model.nq());
  centerOfMassJacobian(r.model, root, d, J);
  const Eigen::MatrixXd fd = contacto::testing::centralJacobian(
      [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(comAt(r.model, root, x)); }, q);
  EXPECT_LT((J - fd).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_GT(J.cwiseAbs().maxCoeff(), 0.1);  // not trivially zero
}

TEST_P(WholeBodyIkTest, ReachesReachableDoubleSupportTargetsFromHalfSitting) {
  const RobotSetup r(GetParam());
  const Model& m = r.model;
  const FixedRoot root(m, r.info.right_sole, r.right_sole_pose);
  WholeBodyIk ik(m, root);
  const Eigen::Isometry3d left = linkAt(m, root, r.half_sitting, r.info.left_sole);
  const Eigen::Vector3d c0 = comAt(m, root, r.half_sitting);
  // CoM forward, towards the right foot and down; left sole held where it is.
  const Eigen::Vector3d target = c0 + Eigen::Vector3d(0.02, -0.04, -0.06);
  const std::vector<IkTask> tasks{IkTask::pose(m, r.info.left_sole, left.linear(), left.translation()),
                                  IkTask::centerOfMass(target), IkTask::posture(r.half_sitting)};
  const IkResult res = ik.solve(tasks, r.half_sitting);
  ASSERT_EQ(res.status, IkStatus::Converged) << toString(res.status);
  EXPECT_LT((comAt(m, root, res.q) - target).norm(), 1e-9);
  const Eigen::Isometry3d left_after = linkAt(m, root, res.q, r.info.left_sole);
  EXPECT_LT((left_after.translation() - left.translation()).norm(), 1e-9);
  EXPECT_LT(angleBetween(left_after.linear(), left.linear()), 1e-9);
  expectWithinLimits(m, res.q);
  EXPECT_LT(res.max_position_error, 1e-9);
  // The reported residuals agree with the independent evaluation.
  EXPECT_NEAR(res.tasks[1].position_error, (comAt(m, root, res.q) - target).norm(), 1e-12);
}

TEST_P(WholeBodyIkTest, ReachesFootLiftAndWristOrientationTargets) {
  const RobotSetup r(GetParam());
  const Model& m = r.model;
  const FixedRoot root(m, r.info.right_sole, r.right_sole_pose);
  WholeBodyIk ik(m, root);
  Eigen::Isometry3d left = linkAt(m, root, r.half_sitting, r.info.left_sole);
  left.translation() += Eigen::Vector3d(0.03, 0.01, 0.05);
  left.linear() = Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()).toRotationMatrix() * left.linear();
  const Eigen::Isometry3d wrist0 = linkAt(m, root, r.half_sitting, r.info.right_wrist);
  const Eigen::Matrix3d wrist = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix() *
                                wrist0.linear();
  // CoM over the right sole centre (single support), xy only.
  const Eigen::Vector3d over = r.right_sole_pose * r.info.right_sole_centre;
  const std::vector<IkTask> tasks{IkTask::pose(m, r.info.left_sole, left.linear(), left.translation()),
                                  IkTask::orientation(m, r.info.right_wrist, wrist),
                                  IkTask::centerOfMass(over, {true, true, false}), IkTask::posture(r.half_sitting)};
  const IkResult res = ik.solve(tasks, r.half_sitting);
  ASSERT_EQ(res.status, IkStatus::Converged) << toString(res.status);
  const Eigen::Isometry3d left_after = linkAt(m, root, res.q, r.info.left_sole);
  EXPECT_LT((left_after.translation() - left.translation()).norm(), 1e-9);
  EXPECT_LT(angleBetween(left_after.linear(), left.linear()), 1e-9);
  EXPECT_LT(angleBetween(linkAt(m, root, res.q, r.info.right_wrist).linear(), wrist), 1e-9);
  EXPECT_LT((comAt(m, root, res.q) - over).head<2>().norm(), 1e-9);
  expectWithinLimits(m, res.q);
}

TEST_P(WholeBodyIkTest, PostureTaskAloneReturnsTheReferenceWithinLimits) {
  // Soft posture only (no hard task): the solution is the reference projected into the limits.
  const RobotSetup r(GetParam());
  const FixedRoot root(r.model, r.info.right_sole, r.right_sole_pose);
  WholeBodyIk ik(r.model, root);
  Eigen::VectorXd target = r.half_sitting;
  target[0] = r.model.upperLimits()[0] + 0.3;  // beyond its limit
  const IkResult res = ik.solve({IkTask::posture(target, 1.0)}, r.half_sitting);
  ASSERT_EQ(res.status, IkStatus::Converged) << toString(res.status);
  EXPECT_NEAR(res.q[0], r.model.upperLimits()[0], 1e-12);
  EXPECT_LT((res.q.tail(r.model.nq() - 1) - target.tail(r.model.nq() - 1)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST_P(WholeBodyIkTest, UnreachableTargetsAreReportedAsFailures) {
  const RobotSetup r(GetParam());
  const Model& m = r.model;
  const FixedRoot root(m, r.info.right_sole, r.right_sole_pose);
  WholeBodyIk ik(m, root);
  const Eigen::Isometry3d left = linkAt(m, root, r.half_sitting, r.info.left_sole);
  const Eigen::Vector3d c0 = comAt(m, root, r.half_sitting);
  const std::vector<IkTask> com_far{IkTask::pose(m, r.info.left_sole, left.linear(), left.translation()),
                                    IkTask::centerOfMass(c0 + Eigen::Vector3d(1.0, 0, 0)),
                                    IkTask::posture(r.half_sitting)};
  const IkResult a = ik.solve(com_far, r.half_sitting);
  EXPECT_FALSE(a.converged());
  EXPECT_NE(a.status, IkStatus::NumericalFailure) << toString(a.status);
  EXPECT_GT(a.max_position_error, 0.1);  // far from the target: no wrong answer passed as a solution
  // Left sole 2 m above the ground while standing on the right one: beyond hip height + leg length.
  Eigen::Isometry3d high = left;
  high.translation().z() += 2.0;
  const IkResult b = ik.solve({IkTask::pose(m, r.info.left_sole, high.linear(), high.translation()),
                               IkTask::posture(r.half_sitting)},
                              r.half_sitting);
  EXPECT_FALSE(b.converged());
  EXPECT_GT(b.max_position_error, 0.1);
  expectWithinLimits(m, b.q);
}

TEST_P(WholeBodyIkTest, BadTasksAreInputErrors) {
  const RobotSetup r(GetParam());
  const FixedRoot root(r.model, r.info.right_sole, r.right_sole_pose);
  WholeBodyIk ik(r.model, root);
  EXPECT_THROW(ik.solve({IkTask::posture(Eigen::VectorXd::Zero(3))}, r.half_sitting), InputError);
  EXPECT_THROW(ik.solve({IkTask::posture(r.half_sitting)}, Eigen::VectorXd::Zero(2)), InputError);
  EXPECT_THROW(IkTask::orientation(r.model, "no_such_link", Eigen::Matrix3d::Identity()), InputError);
  EXPECT_THROW(ik.setJointLimitMargin(-1.0), InputError);
}

INSTANTIATE_TEST_SUITE_P(Robots, WholeBodyIkTest, ::testing::Values("hrp2", "jvrc1"));

TEST(RotationLog, MatchesAngleAxisIncludingNearPi) {
  for (double angle : {0.0, 1e-9, 0.5, 3.0, 3.14159}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    const Eigen::Vector3d v = rotationLog(Eigen::AngleAxisd(angle, axis).toRotationMatrix());
    EXPECT_NEAR(v.norm(), angle, 1e-9);
    if (angle > 1e-6) {
      EXPECT_LT((v.normalized() - axis).norm(), 1e-6);
    }
  }
}
