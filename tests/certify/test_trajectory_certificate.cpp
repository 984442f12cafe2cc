// The trajectory families of the certificate (joint position / velocity / torque limits, contact
// drift) against independent references: dense sampling (5 kHz and finer) of q, q' (the double
// B-spline evaluation), of the torques (the model layer's jointTorques in double with the force
// layer's exact forces) and of the held points (forward kinematics); and deliberately violated
// limits placed between the certificate's own samples, which must never be certified.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/certify/trajectory_certificate.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/model/joint_torques.hpp"
#include "contacto/trajectory/trajectory_check.hpp"
#include "forces/scenarios.hpp"

namespace contacto::testing {
namespace {

using certify::TrajectoryFamily;
using certify::Verdict;

struct Solved {
  ForceOptimizationInput input;
  ForceOptimizationResult result;
};

const Solved& solvedHrp2() {
  static const Solved s = [] {
    ForceOptimizationInput in = makeInput(hrp2Spec());
    ForceOptimizationResult r = optimizeForces(in);
    return Solved{std::move(in), std::move(r)};
  }();
  return s;
}

/// Dense exact values at `samples` + 1 uniform times of [ta, tb]: q, q', tau (nq x n each) and the
/// held points' world positions (3 per point and time).
struct Dense {
  std::vector<double> t;
  Eigen::MatrixXd q, qd, tau;
  std::vector<Eigen::Matrix3Xd> held;  // per time
};

Dense denseValues(const Solved& s, const BSpline& motion, const BSpline& force, double ta, double tb, int samples) {
  const Model& m = *s.input.model;
  ForceOptimizationInput in = s.input;
  in.motion = motion;
  ForceEvaluator ev(in, force);
  FixedRoot root(m, in.root_link, in.root_pose);
  Data<double> d(m);
  std::vector<LinkPoint> links, held;
  const ContactSet& cs = in.contacts;
  for (Eigen::Index si = 0; si < cs.surfaceCount(); ++si) {
    const ContactSurface& surf = cs.surface(si);
    for (Eigen::Index i = 0; i < surf.pointCount(); ++i) links.push_back(m.linkPoint(surf.link, surf.points.col(i)));
    if (si != cs.rootIndex())
      for (int i : driftCheckPoints(surf)) held.push_back(m.linkPoint(surf.link, surf.points.col(i)));
  }
  Dense out;
  out.q.resize(m.nq(), samples + 1);
  out.qd.resize(m.nq(), samples + 1);
  out.tau.resize(m.nq(), samples + 1);
  ForceSample fs;
  Eigen::Matrix3Xd F(3, static_cast<Eigen::Index>(links.size()));
  Eigen::VectorXd tau(m.nq());
  for (int i = 0; i <= samples; ++i) {
    const double t = ta + (tb - ta) * i / samples;
    out.t.push_back(t);
    const Eigen::VectorXd q = motion.evaluate(t), qd = motion.evaluate(t, 1), qdd = motion.evaluate(t, 2);
    out.q.col(i) = q;
    out.qd.col(i) = qd;
    ev.evaluate(t, fs);
    for (std::size_t p = 0; p < fs.points.size(); ++p) F.col(static_cast<Eigen::Index>(p)) = fs.points[p].force;
    forwardKinematics(m, root, d, q, qd, qdd);
    jointTorques(m, root, d, links, F, tau);
    out.tau.col(i) = tau;
    Eigen::Matrix3Xd h(3, static_cast<Eigen::Index>(held.size()));
    for (std::size_t k = 0; k < held.size(); ++k) h.col(static_cast<Eigen::Index>(k)) = pointPosition(m, d, held[k]);
    out.held.push_back(h);
  }
  return out;
}

int coordinateOf(const Model& m, const std::string& joint) { return static_cast<int>(m.jointIndex(joint)); }

TEST(TrajectoryCertificate, EveryFamilyIsCertifiedAndBelowDenseSamplesPerInterval) {
  const Solved& s = solvedHrp2();
  ASSERT_TRUE(nlp::isSolved(s.result.solver.status));
  const Model& m = *s.input.model;
  certify::TrajectoryLimits limits;
  limits.drift_tolerance = 1e-4;
  const auto cert = certify::certifyTrajectory(s.input, s.result.force_spline, s.result.intervals, limits);
  ASSERT_EQ(cert.families.size(), 4u);
  EXPECT_EQ(cert.verdict, Verdict::Certified);
  const double eps = limits.drift_tolerance;
  // Worst (proven - dense) gap per family, relative to the family's scale, for tightness.
  double gap_position = 0, gap_velocity = 0, gap_torque = 0, gap_drift = 0;
  for (std::size_t i = 0; i < s.result.intervals.size(); ++i) {
    const auto [ta, tb] = s.result.intervals[i];
    const Dense d = denseValues(s, s.input.motion, s.result.force_spline, ta, tb, 400);
    for (const auto& fc : cert.families) {
      const certify::IntervalBounds& ib = fc.functions.intervals[i];
      EXPECT_TRUE(ib.certified) << certify::toString(fc.family) << " interval " << i;
      for (std::size_t k = 0; k < fc.constraint_names.size(); ++k) {
        double dense = 1e300;
        const std::string& name = fc.constraint_names[k];
        if (fc.family == TrajectoryFamily::ContactDrift) {
          // "<surface>.<point>.<axis>": the k / 3-th held point, axis k % 3, against its position at t0.
          const Dense d0 = denseValues(s, s.input.motion, s.result.force_spline, s.input.motion.t0(), s.input.motion.t0() + 1e-9, 1);
          for (std::size_t j = 0; j < d.t.size(); ++j)
            dense = std::min(dense, eps - std::abs(d.held[j](static_cast<Eigen::Index>(k % 3), static_cast<Eigen::Index>(k / 3)) -
                                                   d0.held[0](static_cast<Eigen::Index>(k % 3), static_cast<Eigen::Index>(k / 3))));
        } else {
          const int c = coordinateOf(m, name);
          for (std::size_t j = 0; j < d.t.size(); ++j) {
            const auto jj = static_cast<Eigen::Index>(j);
            switch (fc.family) {
              case TrajectoryFamily::JointPosition: {
                double v = 1e300;
                if (std::isfinite(m.lowerLimits()[c])) v = std::min(v, d.q(c, jj) - m.lowerLimits()[c]);
                if (std::isfinite(m.upperLimits()[c])) v = std::min(v, m.upperLimits()[c] - d.q(c, jj));
                dense = std::min(dense, v);
                break;
              }
              case TrajectoryFamily::JointVelocity:
                dense = std::min(dense, 1.0 - std::abs(d.qd(c, jj)) / m.velocityLimits()[c]);
                break;
              default:
                dense = std::min(dense, 1.0 - std::abs(d.tau(c, jj)) / m.effortLimits()[c]);
                break;
            }
          }
        }
        EXPECT_LE(ib.lower[k], dense + 1e-12 * std::max(1.0, std::abs(dense))) << certify::toString(fc.family) << " " << name;
        const double gap = dense - ib.lower[k];
        switch (fc.family) {
          case TrajectoryFamily::JointPosition: gap_position = std::max(gap_position, gap); break;
          case TrajectoryFamily::JointVelocity: gap_velocity = std::max(gap_velocity, gap); break;
          case TrajectoryFamily::JointTorque: gap_torque = std::max(gap_torque, gap); break;
          default: gap_drift = std::max(gap_drift, gap / eps); break;
        }
      }
    }
  }
  // Tight: positions and velocities are exact polynomials (only the Bernstein tolerance, 1e-3 of
  // the margin, and the sampling gap remain); torques within 1 % of the limit; drift within 1e-3 eps.
  EXPECT_LT(gap_position, 2e-3);
  EXPECT_LT(gap_velocity, 2e-3);
  EXPECT_LT(gap_torque, 1e-2);
  EXPECT_LT(gap_drift, 1e-3);
  RecordProperty("gap_position_rad", std::to_string(gap_position));
  RecordProperty("gap_velocity_rel", std::to_string(gap_velocity));
  RecordProperty("gap_torque_rel", std::to_string(gap_torque));
  RecordProperty("gap_drift_rel", std::to_string(gap_drift));
  std::printf("gaps: position %.3g rad, velocity %.3g, torque %.3g (of the limit), drift %.3g (of eps); %.1f ms\n",
              gap_position, gap_velocity, gap_torque, gap_drift, 1e3 * cert.time_s);
}

/// max over joints and dense times of |tau_c| / effort_c (or |q_c'| / v_max,c).
double maxRatio(const Model& m, const Eigen::MatrixXd& values, bool torque) {
  double r = 0.0;
  for (int c = 0; c < m.nq(); ++c) {
    const double lim = torque ? m.effortLimits()[c] : m.velocityLimits()[c];
    if (!std::isfinite(lim) || !(lim > 0.0)) continue;
    r = std::max(r, values.row(c).cwiseAbs().maxCoeff() / lim);
  }
  return r;
}

TEST(TrajectoryCertificate, ATorqueOrVelocityLimitBelowThePeakBetweenSamplesIsNeverCertified) {
  // The test motion's torque peak is the legs' static load at rest (t = 0): a bump of one chest
  // control point adds an inertial torque and velocity peak inside the motion.
  Solved s = solvedHrp2();
  const Model& m = *s.input.model;
  {
    Eigen::MatrixXd P = s.input.motion.controlPoints();
    P(coordinateOf(m, "CHEST_JOINT1"), P.cols() / 3) += 0.2;
    s.input.motion.setControlPoints(P);
  }
  const double t0 = s.input.motion.t0(), t1 = s.input.motion.t1();
  for (const bool torque : {true, false}) {
    SCOPED_TRACE(torque ? "torque" : "velocity");
    // The time of the peak ratio (dense, 20 kHz), then an interval around it on which it is not one
    // of the certificate's 33 uniform samples (the symmetric test motion peaks at T / 2, an
    // interval boundary).
    const Dense all = denseValues(s, s.input.motion, s.result.force_spline, t0, t1, 44000);
    double peak_time = t0, best = -1.0;
    for (std::size_t j = 0; j < all.t.size(); ++j) {
      const double r = maxRatio(m, (torque ? all.tau : all.qd).col(static_cast<Eigen::Index>(j)), torque);
      if (r > best) best = r, peak_time = all.t[j];
    }
    const double ta = std::max(t0, peak_time - 0.0613), tb = std::min(t1, peak_time + 0.0871);
    const std::vector<std::pair<double, double>> around{{ta, tb}};
    const Dense d = denseValues(s, s.input.motion, s.result.force_spline, ta, tb, 4000);
    const Dense c = denseValues(s, s.input.motion, s.result.force_spline, ta, tb, 32);  // the certificate's sample times
    const double dense = maxRatio(m, torque ? d.tau : d.qd, torque), sampled = maxRatio(m, torque ? c.tau : c.qd, torque);
    ASSERT_GT(dense, sampled * (1 + 1e-9)) << "the peak is on a sample: t = " << peak_time;
    certify::TrajectoryLimits limits;
    limits.positions = false;
    limits.torques = torque;
    limits.velocities = !torque;
    limits.drift_tolerance = 0.0;
    auto certifyWith = [&](double scale) {
      (torque ? limits.torque_scale : limits.velocity_scale) = scale;
      return certify::certifyTrajectory(s.input, s.result.force_spline, around, limits);
    };
    // Between the sampled and the dense peak: every sample passes, the truth does not.
    const auto between = certifyWith(0.5 * (sampled + dense));
    ASSERT_EQ(between.families.size(), 1u);
    EXPECT_EQ(between.verdict, Verdict::NotCertified);
    EXPECT_FALSE(between.families[0].uncertified_intervals.empty());
    EXPECT_LT(between.families[0].min_margin_bound, 0.0);
    EXPECT_GE(between.families[0].sampled_min_margin, 0.0);
    // Below the sampled peak: violated. Just above the dense peak: certified.
    EXPECT_EQ(certifyWith(0.99 * sampled).verdict, Verdict::Violated);
    EXPECT_EQ(certifyWith(1.01 * dense).verdict, Verdict::Certified);
    std::printf("%s peak ratio on [%.4f, %.4f] s: sampled %.9g, dense %.9g\n", torque ? "torque" : "velocity", ta, tb,
                sampled, dense);
  }
}

TEST(TrajectoryCertificate, AJointLimitInsideTheMotionIsNeverCertified) {
  const Solved& s = solvedHrp2();
  const Model& m = *s.input.model;
  // Shift RARM_JOINT0 (it moves by 0.5 rad) so that its exact maximum passes its upper limit by
  // 1e-6 rad, between the certificate's samples or not: never certified. 1e-6 rad inside: certified.
  const int c = coordinateOf(m, "RARM_JOINT0");
  ASSERT_TRUE(std::isfinite(m.upperLimits()[c]));
  double peak = -1e300;
  for (int i = 0; i <= 200000; ++i) {
    const double t = s.input.motion.t0() + (s.input.motion.t1() - s.input.motion.t0()) * i / 200000;
    peak = std::max(peak, s.input.motion.evaluate(t)[c]);
  }
  auto shifted = [&](double delta) {
    BSpline q = s.input.motion;
    Eigen::MatrixXd P = q.controlPoints();
    P.row(c).array() += delta;  // partition of unity: q_c(t) + delta exactly (up to rounding)
    q.setControlPoints(P);
    Solved t{s.input, s.result};
    t.input.motion = q;
    return t;
  };
  certify::TrajectoryLimits limits;
  limits.velocities = limits.torques = false;
  limits.drift_tolerance = 0.0;
  const Solved outside = shifted(m.upperLimits()[c] - peak + 1e-6);
  const auto bad = certify::certifyTrajectory(outside.input, outside.result.force_spline, outside.result.intervals, limits);
  ASSERT_EQ(bad.families.size(), 1u);
  EXPECT_NE(bad.verdict, Verdict::Certified);
  EXPECT_EQ(bad.families[0].worst_constraint, "RARM_JOINT0");
  EXPECT_LT(bad.families[0].min_margin_bound, -1e-6 * (1 - 1e-3));
  const Solved inside = shifted(m.upperLimits()[c] - peak - 1e-6);
  const auto good = certify::certifyTrajectory(inside.input, inside.result.force_spline, inside.result.intervals, limits);
  EXPECT_EQ(good.verdict, Verdict::Certified);
  EXPECT_GE(good.families[0].min_margin_bound, 0.0);
  EXPECT_LE(good.families[0].min_margin_bound, 1e-6 + 1e-9);
}

TEST(TrajectoryCertificate, DriftBeyondItsBoundIsNeverCertified) {
  const Solved& s = solvedHrp2();
  // The test motion keeps the legs still: the left sole's drift is rounding only. A motion that
  // bends the left knee by a bump moves it: with eps below its dense drift, never certified.
  const Model& m = *s.input.model;
  const int knee = coordinateOf(m, "LLEG_JOINT3");
  BSpline q = s.input.motion;
  Eigen::MatrixXd P = q.controlPoints();
  P(knee, P.cols() / 2) += 1e-3;  // one control point: a smooth bump in the middle
  q.setControlPoints(P);
  Solved bumped{s.input, s.result};
  bumped.input.motion = q;
  double drift = 0.0;
  const Dense d0 = denseValues(s, q, s.result.force_spline, q.t0(), q.t0() + 1e-9, 1);
  for (const auto& [ta, tb] : s.result.intervals) {
    const Dense d = denseValues(s, q, s.result.force_spline, ta, tb, 400);
    for (const auto& h : d.held) drift = std::max(drift, (h - d0.held[0]).cwiseAbs().maxCoeff());
  }
  ASSERT_GT(drift, 1e-5);
  certify::TrajectoryLimits limits;
  limits.positions = limits.velocities = limits.torques = false;
  limits.drift_tolerance = 0.9 * drift;
  const auto bad = certify::certifyTrajectory(bumped.input, bumped.result.force_spline, bumped.result.intervals, limits);
  EXPECT_NE(bad.verdict, Verdict::Certified);
  limits.drift_tolerance = 1.01 * drift;
  const auto good = certify::certifyTrajectory(bumped.input, bumped.result.force_spline, bumped.result.intervals, limits);
  EXPECT_EQ(good.verdict, Verdict::Certified);
  EXPECT_LE(good.families[0].min_margin_bound, 0.01 * drift + 1e-12);
  EXPECT_GE(good.families[0].min_margin_bound, 0.0);
}

}  // namespace
}  // namespace contacto::testing
