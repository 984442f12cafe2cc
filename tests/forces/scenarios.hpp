#pragma once
// Test motions for the force layer, built here (independently of the motion layer): the upper
// body (chest pitch, shoulders) moves smoothly around half-sitting while the legs keep their
// angles, so with the right sole as the fixed root BOTH soles stay exactly where they are (double
// support), and the CoM accelerates horizontally (friction is needed). The single-support variant
// first shifts the pelvis over the right sole with parallel hip/ankle roll (found by bisection on
// the CoM), lifts the left foot, then moves the upper body the same way.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/forces/force_optimization.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/posture.hpp"
#include "../testing/data.hpp"

namespace contacto::testing {

struct RobotSpec {
  std::string robot, urdf;
  double base_height;
  std::string right_link, left_link;
  std::vector<std::pair<std::string, double>> upper_body;  // joint, amplitude [rad]
  std::string r_hip_roll, r_ankle_roll, l_hip_roll, l_ankle_roll, l_hip_pitch, l_knee, l_ankle_pitch;
};

inline RobotSpec hrp2Spec() {
  return {"hrp2", "hrp2.urdf", 0.648702, "RLEG_LINK5", "LLEG_LINK5",
          {{"CHEST_JOINT1", 0.20}, {"RARM_JOINT0", -0.5}, {"LARM_JOINT0", -0.4}},
          "RLEG_JOINT1", "RLEG_JOINT5", "LLEG_JOINT1", "LLEG_JOINT5", "LLEG_JOINT2", "LLEG_JOINT3", "LLEG_JOINT4"};
}

inline RobotSpec jvrc1Spec() {
  return {"jvrc1", "jvrc1.urdf", 0.8275, "R_ANKLE_P_S", "L_ANKLE_P_S",
          {{"WAIST_P", 0.20}, {"R_SHOULDER_P", -0.5}, {"L_SHOULDER_P", -0.4}},
          "R_HIP_R", "R_ANKLE_R", "L_HIP_R", "L_ANKLE_R", "L_HIP_P", "L_KNEE", "L_ANKLE_P"};
}

inline std::shared_ptr<const Model> loadRobot(const RobotSpec& spec) {
  static std::vector<std::pair<std::string, std::shared_ptr<const Model>>> cache;
  for (const auto& [name, m] : cache)
    if (name == spec.robot) return m;
  auto m = std::make_shared<const Model>(Model::fromUrdfFile(robotFile(spec.robot, spec.urdf)));
  cache.emplace_back(spec.robot, m);
  return m;
}

/// World pose of `link` for posture q with the URDF root at height base_height (identity orientation).
inline Eigen::Isometry3d linkPose(const Model& model, const Eigen::VectorXd& q, double base_height,
                                  const std::string& link) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(0, 0, base_height);
  FixedRoot froot(model, model.urdfRootLink(), base);
  Data<double> data(model);
  forwardKinematics(model, froot, data, q);
  return toIsometry(framePose(model, data, model.linkIndex(link)));
}

inline Eigen::Vector3d comOf(const Model& model, const FixedRoot& root, const Eigen::VectorXd& q) {
  Data<double> data(model);
  forwardKinematics(model, root, data, q);
  return centerOfMass(model, data);
}

struct TestMotionOptions {
  bool single_support = false;
  double duration = 2.2;
  int motion_control_points = 22;  // degree 5: 17 uniform spans, aligned with 20 cubic force control points
  double amplitude_scale = 1.0;
  double mu = 0.7;
  double contact_scale = 1.0;
};

/// A complete force-optimization input on a test motion.
inline ForceOptimizationInput makeInput(const RobotSpec& spec, const TestMotionOptions& o = {}) {
  auto model = loadRobot(spec);
  const Model& m = *model;
  Eigen::VectorXd q0 = loadPosture(m, robotFile(spec.robot, "halfsitting.yaml"));
  const Eigen::Isometry3d rightAtHs = linkPose(m, q0, spec.base_height, spec.right_link);
  if (o.single_support) {
    // Parallel hip/ankle roll moves the pelvis sideways over the right sole; bisection on CoM y.
    ContactSetOptions co;
    co.mu = o.mu;
    co.root = "RightFoot";
    co.surfaces = {"RightFoot"};
    const ContactSet cs = loadContactSet(robotFile(spec.robot, "contacts.yaml"), co);
    const Eigen::Vector3d centre = rightAtHs * cs.root().points.rowwise().mean();
    FixedRoot root(m, spec.right_link, rightAtHs);
    auto rolled = [&](double a) {
      Eigen::VectorXd q = q0;
      for (const auto& j : {spec.r_hip_roll, spec.l_hip_roll}) q[m.jointIndex(j)] += a;
      for (const auto& j : {spec.r_ankle_roll, spec.l_ankle_roll}) q[m.jointIndex(j)] -= a;
      // lift the left foot: more knee flexion, compensated at hip and ankle
      q[m.jointIndex(spec.l_knee)] += 0.3;
      q[m.jointIndex(spec.l_hip_pitch)] -= 0.15;
      q[m.jointIndex(spec.l_ankle_pitch)] -= 0.15;
      return q;
    };
    auto err = [&](double a) { return comOf(m, root, rolled(a)).y() - centre.y(); };
    double lo = -0.4, hi = 0.4;
    if (err(lo) > 0) std::swap(lo, hi);
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (err(mid) < 0 ? lo : hi) = mid;
    }
    q0 = rolled(0.5 * (lo + hi));
  }
  // q(t) = q0 + sum_j a_j (1 - cos(2 pi t / T)) / 2: starts and ends at rest.
  const double T = o.duration;
  const int N = 221;
  std::vector<double> times(N);
  Eigen::MatrixXd samples(m.nq(), N);
  for (int i = 0; i < N; ++i) {
    const double t = T * i / (N - 1);
    times[i] = t;
    Eigen::VectorXd q = q0;
    const double s = 0.5 * (1.0 - std::cos(2.0 * M_PI * t / T));
    for (const auto& [joint, amp] : spec.upper_body) q[m.jointIndex(joint)] += o.amplitude_scale * amp * s;
    samples.col(i) = q;
  }
  const int degree = 5;
  BSpline motion = BSpline::fit(degree, BSpline::clampedUniformKnots(degree, o.motion_control_points, 0.0, T), times,
                                samples);

  ContactSetOptions co;
  co.mu = o.mu;
  co.root = "RightFoot";
  co.surfaces = o.single_support ? std::vector<std::string>{"RightFoot"}
                                 : std::vector<std::string>{"RightFoot", "LeftFoot"};
  co.scale = o.contact_scale;
  ContactSet contacts = loadContactSet(robotFile(spec.robot, "contacts.yaml"), co);
  // The root pose is the right sole's at q(0) (the legs do not move: it is rightAtHs in double support).
  const Eigen::Isometry3d rootPose = rightAtHs;
  ForceOptimizationInput in{model, spec.right_link, rootPose, contacts, motion, ForceProblemSettings{}, SolverSettings{}};
  return in;
}

}  // namespace contacto::testing
