// The shipped motions, checked densely (> 1 kHz, on a grid offset from the generator's own check)
// against references computed here from the robot data and closed-form profiles.
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "robot_fixture.hpp"

using namespace contacto;
using contacto::motion_testing::robot;
using contacto::motion_testing::RobotSetup;
using contacto::motion_testing::shippedMotion;

namespace {

// Tolerances: the paper's epsilon for held bodies; CoM tracking of the fitted spline.
constexpr double kHeldPosition = 1e-4;     // m
constexpr double kHeldOrientation = 1e-3;  // rad
constexpr double kComTracking = 5e-5;      // m

double quintic(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

/// CoM reference written independently of the generator.
Eigen::Vector3d comReference(const MotionSpec& s, const Eigen::Vector3d& c0, double t) {
  if (s.kind == MotionKind::SwayCom) {
    const double r = s.sway_ramp, T = s.duration;
    const double window = t < r ? quintic(t / r) : (t > T - r ? quintic((T - t) / r) : 1.0);
    return c0 + Eigen::Vector3d(0, s.com_offset * window * std::sin(2 * std::numbers::pi * s.sway_frequency * t), 0);
  }
  return c0 + Eigen::Vector3d(0, 0, s.com_offset * quintic(t / s.duration));
}

class ShippedMotionTest : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(ShippedMotionTest, HeldBodiesComProfileAndJointLimitsHoldDensely) {
  const GeneratedMotion& g = shippedMotion(GetParam());
  const MotionSpec& s = g.spec;
  const RobotSetup& r = robot(GetParam().substr(0, GetParam().find('_')));
  const Model& m = r.model;
  // Root placed from half-sitting's floating base: the right sole where half-sitting has it.
  EXPECT_EQ(g.motion.root_link, r.info.right_sole);
  EXPECT_LT((g.motion.root_pose.matrix() - r.right_sole_pose.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  const FixedRoot root(m, r.info.right_sole, r.right_sole_pose);
  Data<double> d(m);
  forwardKinematics(m, root, d, r.half_sitting);
  const Eigen::Isometry3d left_hs = toIsometry(framePose(m, d, m.linkIndex(r.info.left_sole)));
  Eigen::Vector3d c0 = centerOfMass(m, d);
  Eigen::Isometry3d left_target = left_hs;
  if (s.kind == MotionKind::SingleSupportLowerCom) {
    left_target.translation().z() += s.foot_lift;
    const Eigen::Vector3d over = r.right_sole_pose * r.info.right_sole_centre;
    c0.head<2>() = over.head<2>();
  }
  forwardKinematics(m, root, d, g.motion.position(0.0));
  const Eigen::Matrix3d wrist0 = framePose(m, d, m.linkIndex(r.info.right_wrist)).rotation;

  double drift_p = 0, drift_r = 0, wrist = 0, com = 0, limit = 0;
  const double T = g.motion.duration();
  ASSERT_NEAR(T, s.duration, 1e-12);
  const int n = static_cast<int>(std::ceil(T * 1500.0));  // 1.5 kHz, not the generator's 1 kHz grid
  for (int i = 0; i <= n; ++i) {
    const double t = T * i / n;
    const Eigen::VectorXd q = g.motion.position(t);
    forwardKinematics(m, root, d, q);
    const Pose<double> left = framePose(m, d, m.linkIndex(r.info.left_sole));
    drift_p = std::max(drift_p, (left.translation - left_target.translation()).norm());
    drift_r = std::max(drift_r, Eigen::AngleAxisd(left.rotation * left_target.linear().transpose()).angle());
    if (!s.wrist_link.empty()) {
      const Eigen::Matrix3d R = framePose(m, d, m.linkIndex(s.wrist_link)).rotation;
      wrist = std::max(wrist, Eigen::AngleAxisd(R * wrist0.transpose()).angle());
    }
    com = std::max(com, (centerOfMass(m, d) - comReference(s, c0, t)).norm());
    limit = std::max({limit, (m.lowerLimits() - q).maxCoeff(), (q - m.upperLimits()).maxCoeff()});
  }
  EXPECT_LE(drift_p, kHeldPosition);
  EXPECT_LE(drift_r, kHeldOrientation);
  EXPECT_LE(wrist, kHeldOrientation);
  EXPECT_LE(com, kComTracking);
  EXPECT_LE(limit, 0.0);
  // The generator's own report says the same.
  EXPECT_LE(g.check.max_position_drift, kHeldPosition);
  EXPECT_LE(g.check.max_orientation_drift, kHeldOrientation);
  EXPECT_LE(g.check.max_com_error, kComTracking);
  EXPECT_GE(g.check.samples, static_cast<int>(T * 1000));
  EXPECT_EQ(g.check.max_joint_limit_violation, 0.0);
  // The motion does move: the CoM ends 0.10 m lower, or sways by the amplitude.
  forwardKinematics(m, root, d, g.motion.position(T));
  if (s.kind != MotionKind::SwayCom) {
    EXPECT_NEAR(centerOfMass(m, d).z() - c0.z(), s.com_offset, kComTracking);
  } else {
    forwardKinematics(m, root, d, g.motion.position(2.25));  // a crest of sin(2 pi t), window = 1
    EXPECT_NEAR(centerOfMass(m, d).y() - c0.y(), s.com_offset, kComTracking);
  }
}

TEST_P(ShippedMotionTest, SplineIsDegreeFiveWithUniformKnotsAndStartsAndStopsAtRest) {
  const GeneratedMotion& g = shippedMotion(GetParam());
  const BSpline& q = g.motion.trajectory;
  EXPECT_EQ(q.degree(), 5);
  EXPECT_EQ(q.numControlPoints(), g.spec.control_points);
  const auto& b = q.breakpoints();
  ASSERT_EQ(static_cast<int>(b.size()), g.spec.control_points - 5 + 1);
  for (std::size_t i = 1; i < b.size(); ++i) EXPECT_NEAR(b[i] - b[i - 1], g.spec.duration / (b.size() - 1), 1e-12);
  // Minimum-jerk profiles start and end at rest; the fitted joints nearly so.
  EXPECT_LT(q.evaluate(0.0, 1).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT(q.evaluate(q.t1(), 1).cwiseAbs().maxCoeff(), 2e-3);
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedMotionTest, ::testing::ValuesIn(shippedMotionNames()),
                         [](const auto& info) { return info.param; });

TEST(MotionGenerator, UnreachableProfileFailsNamingTheKeyframe) {
  const RobotSetup& r = robot("hrp2");
  MotionSpec s = shippedMotionSpec(r.info, MotionKind::LowerCom, r.half_sitting);
  s.com_offset = -0.7;  // below the ankles: impossible
  s.keyframe_step = 0.05;
  try {
    generateMotion(r.model, s);
    FAIL() << "expected NumericError";
  } catch (const NumericError& e) {
    EXPECT_NE(std::string(e.what()).find("keyframe IK failed at t ="), std::string::npos) << e.what();
  }
}

TEST(MotionGenerator, InconsistentSpecsAreInputErrors) {
  const RobotSetup& r = robot("jvrc1");
  const MotionSpec good = shippedMotionSpec(r.info, MotionKind::LowerCom, r.half_sitting);
  auto expectError = [&](auto change, const std::string& needle) {
    MotionSpec s = good;
    change(s);
    try {
      generateMotion(r.model, s);
      FAIL() << "expected InputError mentioning " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError([](MotionSpec& s) { s.root_link = "RLEG_LINK5"; }, "root_link 'RLEG_LINK5'");
  expectError([](MotionSpec& s) { s.held_links = {"nope"}; }, "held link 'nope'");
  expectError([](MotionSpec& s) { s.duration = 0; }, "duration");
  expectError([](MotionSpec& s) { s.reference_posture.resize(3); }, "reference_posture has 3 entries");
  expectError([](MotionSpec& s) { s.control_points = 4; }, "control_points");
  expectError([](MotionSpec& s) { s.kind = MotionKind::SingleSupportLowerCom; }, "lifted_link");
  EXPECT_EQ(motionKindFromString("sway_com"), MotionKind::SwayCom);
  EXPECT_THROW(motionKindFromString("walk"), InputError);
  EXPECT_THROW(shippedMotionSpec(r.model, "jvrc1_walk", r.robotDir()), InputError);
}
