// Exact evaluation and dense check of a trajectory solution (trajectory_check.hpp): the exact
// route agrees with the jet route at interval midpoints, Newton-Euler holds, the limit checks find
// the extrema dense sampling finds (and never less), the drift of a shipped motion that holds both
// feet is tiny while a free motion drifts.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/motion/motion_csv.hpp"
#include "contacto/trajectory/interval_forces.hpp"
#include "contacto/trajectory/trajectory_check.hpp"
#include "testing/data.hpp"

using namespace contacto;
using contacto::testing::dataDir;
using contacto::testing::robotFile;

namespace {

struct Hrp2 {
  Model model = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  Eigen::VectorXd q0 = loadPosture(model, robotFile("hrp2", "halfsitting.yaml"));
  ContactSet contacts = [] {
    ContactSetOptions o;
    o.mu = 0.7;
    o.root = "RightFoot";
    return loadContactSet(robotFile("hrp2", "contacts.yaml"), o);
  }();
  Eigen::Isometry3d root_pose = [this] {
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation().z() = 0.648702;
    return linkPoseFromBase(model, model.linkIndex("RLEG_LINK5"), base, q0);
  }();
  FixedRoot root{model, "RLEG_LINK5", root_pose};
  TrajectoryContacts tc{model, contacts, root_pose};
};

BSpline wiggle(const Hrp2& h, double amplitude, int n = 12) {
  Eigen::MatrixXd P(h.model.nq(), n);
  for (int i = 0; i < h.model.nq(); ++i)
    for (int k = 0; k < n; ++k) P(i, k) = h.q0[i] + amplitude * std::sin(0.9 * i + 1.3 * k);
  return BSpline(5, BSpline::clampedUniformKnots(5, n, 0.0, 1.0), P);
}

BSpline someForces(const Hrp2& h) {
  Eigen::MatrixXd F(h.tc.reduced_dimension, 13);
  for (int d = 0; d < F.rows(); ++d)
    for (int k = 0; k < F.cols(); ++k) F(d, k) = 30 * std::sin(0.7 * d + 0.5 * k) + (d % 3 == 2 ? 90.0 : 0.0);
  return BSpline(3, BSpline::clampedUniformKnots(3, 13, 0.0, 1.0), F);
}

std::vector<double> grid(double T, int n) {
  std::vector<double> t;
  for (int i = 0; i <= n; ++i) t.push_back(T * i / n);
  return t;
}

TEST(TrajectoryCheck, ExactEvaluationAgreesWithTheJetsAndNewtonEuler) {
  const Hrp2 h;
  const BSpline q = wiggle(h, 0.2), ft = someForces(h);
  const double T = 1.9, sa = 0.31, sb = 0.37;
  IntervalDerivatives<5> kin(h.model, h.root, h.tc.points, q.degree());
  IntervalForces<5> forces(h.tc, h.model.nq(), q.degree(), ft.degree());
  expandWithDerivatives<5>(h.model, h.root, q, sa, sb, T, kin);
  forcesWithDerivatives<5>(h.model, h.root, h.tc, ft, sa, sb, kin, forces);
  torquesWithDerivatives<5>(h.model, h.root, forces.world_matrix, kin);
  const TrajectorySample x = evaluateTrajectory(h.model, h.root, h.tc, q, ft, T, T * 0.5 * (sa + sb));
  for (int i = 0; i < h.model.nq(); ++i) EXPECT_NEAR(x.tau[i], kin.torque[i][0], 1e-9 * (1 + std::abs(x.tau[i])));
  for (std::size_t k = 0; k < h.tc.points.size(); ++k)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(x.forces(a, static_cast<Eigen::Index>(k)), forces.world[k][a][0], 1e-9);
  // Newton-Euler with the exact d_f.
  Data<double> d(h.model);
  const Vector6<double> df = newtonEulerWrench(h.model, h.root, d, x.q, x.qd, x.qdd);
  Vector6<double> sum = Vector6<double>::Zero();
  for (Eigen::Index k = 0; k < x.forces.cols(); ++k) {
    sum.head<3>() += x.forces.col(k);
    sum.tail<3>() += x.points.col(k).cross(x.forces.col(k));
  }
  EXPECT_LT((sum - df).norm(), 1e-9 * df.norm());
  EXPECT_THROW(evaluateTrajectory(h.model, h.root, h.tc, q, ft, T, T * 1.01), NumericError);
}

TEST(TrajectoryCheck, LimitsAreExactExtremaNotSamples) {
  const Hrp2 h;
  BSpline q = wiggle(h, 0.05);
  // Push one joint beyond its upper limit in the middle of the motion.
  const int j = h.model.jointIndex("RARM_JOINT0");
  Eigen::MatrixXd P = q.controlPoints();
  for (int k = 4; k <= 8; ++k) P(j, k) = h.model.upperLimits()[j] + 0.3;
  q.setControlPoints(P);
  const BSpline ft = someForces(h);
  const double T = 2.0;
  TrajectoryLimitSettings lim;
  lim.velocity_scale = 0.5;
  const TrajectoryCheck c = checkTrajectory(h.model, h.root, h.contacts, h.tc, q, ft, T, grid(T, 50), lim);
  double sampled_violation = 0.0, sampled_ratio = 0.0;
  std::string vjoint;
  for (int i = 0; i <= 200000; ++i) {
    const double s = i / 200000.0;
    const Eigen::VectorXd x = q.evaluate(s), v = q.evaluate(s, 1) / T;
    for (int cc = 0; cc < h.model.nq(); ++cc) {
      sampled_violation = std::max({sampled_violation, h.model.lowerLimits()[cc] - x[cc], x[cc] - h.model.upperLimits()[cc]});
      sampled_ratio = std::max(sampled_ratio, std::abs(v[cc]) / (0.5 * h.model.velocityLimits()[cc]));
    }
  }
  EXPECT_GT(sampled_violation, 0.05);
  EXPECT_GE(c.max_joint_limit_violation, sampled_violation - 1e-12);
  EXPECT_NEAR(c.max_joint_limit_violation, sampled_violation, 1e-8);
  EXPECT_EQ(c.joint_limit_joint, "RARM_JOINT0");
  EXPECT_DOUBLE_EQ(c.min_joint_limit_margin, -c.max_joint_limit_violation);
  EXPECT_GE(c.max_velocity_limit_ratio, sampled_ratio - 1e-12);
  EXPECT_NEAR(c.max_velocity_limit_ratio, sampled_ratio, 1e-6 * sampled_ratio);
  // Torque ratio: the maximum over the given times of |tau| / limit, by direct evaluation.
  double ratio = 0.0;
  for (double t : grid(T, 50)) {
    const TrajectorySample x = evaluateTrajectory(h.model, h.root, h.tc, q, ft, T, t);
    for (int cc = 0; cc < h.model.nq(); ++cc) ratio = std::max(ratio, std::abs(x.tau[cc]) / h.model.effortLimits()[cc]);
  }
  EXPECT_DOUBLE_EQ(c.max_torque_limit_ratio, ratio);
  EXPECT_GT(ratio, 0.01);
  EXPECT_EQ(c.samples, 51);
}

TEST(TrajectoryCheck, DriftOfAMotionHoldingBothFeetIsTiny) {
  const Hrp2 h;
  MotionCsvLoadOptions o;
  o.root_link = "RLEG_LINK5";
  const JointMotion motion = loadMotionCsv(h.model, dataDir() + "/motions/hrp2_lower_com.csv", o);
  const double T = motion.duration();
  std::vector<double> knots = motion.trajectory.knots();
  for (double& u : knots) u /= T;
  const BSpline q(motion.trajectory.degree(), knots, motion.trajectory.controlPoints());
  const FixedRoot root = motion.fixedRoot(h.model);
  const TrajectoryContacts tc(h.model, h.contacts, motion.root_pose);
  const TrajectoryCheck held = checkTrajectory(h.model, root, h.contacts, tc, q, someForces(h), T, grid(T, 200));
  EXPECT_LT(held.max_contact_drift_m, 1e-6);
  EXPECT_EQ(held.max_joint_limit_violation, 0.0);
  EXPECT_GT(held.min_joint_limit_margin, 0.0);
  // A free wiggle moves the left foot by centimetres.
  const TrajectoryCheck free = checkTrajectory(h.model, h.root, h.contacts, h.tc, wiggle(h, 0.1), someForces(h), T, grid(T, 200));
  EXPECT_GT(free.max_contact_drift_m, 0.01);
  EXPECT_EQ(free.drift_surface, "LeftFoot");
}

TEST(TrajectoryCheck, DriftPointsSpanTheLargestTriangle) {
  ContactSurface s = makeContactSurface("S", "L", 0.5,
                                        (Eigen::Matrix3Xd(3, 5) << 0, 1, 1, 0, 0.5, 0, 0, 2, 2, 1, 0, 0, 0, 0, 0).finished(),
                                        Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::Zero());
  const std::vector<int> idx = driftCheckPoints(s);
  const Eigen::Vector3d a = s.points.col(idx[0]), b = s.points.col(idx[1]), c = s.points.col(idx[2]);
  EXPECT_NEAR((b - a).cross(c - a).norm(), 2.0, 1e-12);  // half of the 1 x 2 rectangle, doubled
  ContactSurface line = makeContactSurface("L", "L", 0.5, (Eigen::Matrix3Xd(3, 3) << 0, 1, 2, 0, 0, 0, 0, 0, 0).finished(),
                                           Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::Zero());
  EXPECT_THROW(driftCheckPoints(line), InputError);
}

}  // namespace
