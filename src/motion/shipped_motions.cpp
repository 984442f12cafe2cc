#include "contacto/motion/shipped_motions.hpp"

#include <algorithm>
#include <cmath>

#include <yaml-cpp/yaml.h>

#include "contacto/core/error.hpp"
#include "contacto/model/posture.hpp"

namespace contacto {

namespace {

/// "<file>: <key>: <what>" for the shipped-motion files.
[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what) {
  throw InputError(file + ": " + key + ": " + what);
}

double number(const YAML::Node& root, const std::string& file, const std::string& key) {
  const YAML::Node n = root[key];
  if (!n) fail(file, key, "missing (expected a number)");
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) fail(file, key, "expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(file, key, "expected a number");
  }
}

std::string text(const YAML::Node& root, const std::string& file, const std::string& key) {
  const YAML::Node n = root[key];
  if (!n || !n.IsScalar() || n.as<std::string>().empty()) fail(file, key, "missing (expected a link name)");
  return n.as<std::string>();
}

}  // namespace

ShippedRobot shippedRobot(const std::string& name, const std::string& robot_dir) {
  if (name != "hrp2" && name != "jvrc1") throw InputError("shipped robot '" + name + "': expected hrp2 or jvrc1");
  const std::string file = robot_dir + "/shipped_motions.yaml";
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError(file + ": cannot open (the shipped motions' robot values, data/robots/<robot>/)");
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": malformed YAML: " + e.what());
  }
  if (!root.IsMap()) throw InputError(file + ": expected a map of keys");
  static const std::vector<std::string> keys{"urdf_root_link", "base_height", "right_sole",     "left_sole",
                                             "right_wrist",    "right_sole_centre", "sway_amplitude", "posture_weights"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) fail(file, key, "unknown key");
  }
  ShippedRobot r;
  r.name = name;
  r.urdf_root_link = text(root, file, "urdf_root_link");
  r.base_height = number(root, file, "base_height");
  r.right_sole = text(root, file, "right_sole");
  r.left_sole = text(root, file, "left_sole");
  r.right_wrist = text(root, file, "right_wrist");
  const YAML::Node c = root["right_sole_centre"];
  if (!c || !c.IsSequence() || c.size() != 3) fail(file, "right_sole_centre", "expected a list of 3 numbers (m)");
  try {
    for (int i = 0; i < 3; ++i) r.right_sole_centre[i] = c[i].as<double>();
  } catch (const YAML::Exception&) {
    fail(file, "right_sole_centre", "expected a list of 3 numbers (m)");
  }
  if (!r.right_sole_centre.allFinite()) fail(file, "right_sole_centre", "expected finite numbers");
  r.sway_amplitude = number(root, file, "sway_amplitude");
  if (!(r.sway_amplitude > 0.0)) fail(file, "sway_amplitude", "expected a number > 0 (m)");
  const YAML::Node w = root["posture_weights"];
  if (w && !w.IsNull()) {
    if (!w.IsMap()) fail(file, "posture_weights", "expected a map joint: weight");
    for (const auto& kv : w) {
      const std::string joint = kv.first.as<std::string>();
      double v = 0.0;
      try {
        v = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        fail(file, "posture_weights." + joint, "expected a number >= 0");
      }
      if (!(v >= 0.0) || !std::isfinite(v)) fail(file, "posture_weights." + joint, "expected a number >= 0");
      r.posture_weights.emplace_back(joint, v);
    }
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
        return shippedMotionSpec(shippedRobot(robot, robot_dir), k, q);
      }
  std::string names;
  for (const auto& n : shippedMotionNames()) names += " " + n;
  throw InputError("shipped motion '" + motion_name + "': expected one of" + names);
}

}  // namespace contacto
