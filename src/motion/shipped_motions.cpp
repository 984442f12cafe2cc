#include "contacto/motion/shipped_motions.hpp"

#include "contacto/core/error.hpp"
#include "contacto/model/posture.hpp"

namespace contacto {

ShippedRobot shippedRobot(const std::string& name) {
  ShippedRobot r;
  r.name = name;
  if (name == "hrp2") {
    r.urdf_root_link = "BODY";
    r.base_height = 0.648702;  // halfsitting.yaml header (sot-hrp2 free-flyer; soles at z = 0)
    r.right_sole = "RLEG_LINK5";
    r.left_sole = "LLEG_LINK5";
    r.right_wrist = "RARM_LINK6";
    // Corners x in [-0.1, 0.13], y in [-0.075, 0.056], z = -0.105 (contacts.yaml RightFoot).
    r.right_sole_centre = Eigen::Vector3d(0.015, -0.0095, -0.105);
    // CoP peaks at |y| ~ 0.137 m (outer sole edges at |y| = 0.170 m): see docs/motion.md.
    r.sway_amplitude = 0.025;
    // The chest pitch (limit -5 deg backwards) would otherwise lean back into its limit.
    r.posture_weights = {{"CHEST_JOINT0", 20.0}, {"CHEST_JOINT1", 20.0}};
  } else if (name == "jvrc1") {
    r.urdf_root_link = "base_link";
    r.base_height = 0.8275;  // halfsitting.yaml header (mc_rtc _default_attitude)
    r.right_sole = "R_ANKLE_P_S";
    r.left_sole = "L_ANKLE_P_S";
    r.right_wrist = "r_wrist";
    // contacts.yaml RightFoot surface_origin = centre of its corners.
    r.right_sole_centre = Eigen::Vector3d(0.030310330912470818, -0.001216750591993332, -0.10773589462041855);
    // Higher CoM and narrower soles than HRP-2: CoP peaks at |y| ~ 0.116 m (edges at 0.144 / 0.149 m).
    r.sway_amplitude = 0.02;
  } else {
    throw InputError("shipped robot '" + name + "': expected hrp2 or jvrc1");
  }
  return r;
}

std::vector<std::string> shippedMotionNames() {
  std::vector<std::string> names;
  for (const char* robot : {"hrp2", "jvrc1"})
    for (MotionKind k : {MotionKind::LowerCom, MotionKind::SingleSupportLowerCom, MotionKind::SwayCom})
      names.push_back(std::string(robot) + "_" + toString(k));
  return names;
}

MotionSpec shippedMotionSpec(const ShippedRobot& robot, MotionKind kind, const Eigen::VectorXd& half_sitting) {
  MotionSpec s;
  s.name = robot.name + "_" + toString(kind);
  s.kind = kind;
  s.reference_posture = half_sitting;
  s.base_pose = Eigen::Isometry3d::Identity();
  s.base_pose.translation() = Eigen::Vector3d(0, 0, robot.base_height);
  s.root_link = robot.right_sole;
  s.degree = 5;
  s.keyframe_step = 0.01;
  s.joint_posture_weights = robot.posture_weights;
  switch (kind) {
    case MotionKind::LowerCom:  // paper Fig. 3: lower the CoM by 0.10 m in 2.2 s, double support
      s.duration = 2.2;
      s.com_offset = -0.10;
      s.held_links = {robot.left_sole};
      s.control_points = 16;  // 11 spans of 0.2 s: the paper's N = 11 intervals
      break;
    case MotionKind::SingleSupportLowerCom:  // paper Fig. 2: single support, right wrist orientation held
      s.duration = 2.2;
      s.com_offset = -0.10;
      s.lifted_link = robot.left_sole;
      s.foot_lift = 0.05;
      s.wrist_link = robot.right_wrist;
      s.support_point = robot.right_sole_centre;
      s.control_points = 16;  // 11 spans of 0.2 s
      break;
    case MotionKind::SwayCom:  // 1 Hz lateral sway, 4 periods, 1 s on / off windows
      s.duration = 4.0;
      s.com_offset = robot.sway_amplitude;
      s.sway_frequency = 1.0;
      s.sway_ramp = 1.0;
      s.held_links = {robot.left_sole};
      s.control_points = 45;  // 40 spans of 0.1 s: ten per period
      break;
  }
  return s;
}

MotionSpec shippedMotionSpec(const Model& model, const std::string& motion_name, const std::string& robot_dir) {
  for (const char* robot : {"hrp2", "jvrc1"})
    for (MotionKind k : {MotionKind::LowerCom, MotionKind::SingleSupportLowerCom, MotionKind::SwayCom})
      if (motion_name == std::string(robot) + "_" + toString(k)) {
        const Eigen::VectorXd q = loadPosture(model, robot_dir + "/halfsitting.yaml");
        return shippedMotionSpec(shippedRobot(robot), k, q);
      }
  std::string names;
  for (const auto& n : shippedMotionNames()) names += " " + n;
  throw InputError("shipped motion '" + motion_name + "': expected one of" + names);
}

}  // namespace contacto
