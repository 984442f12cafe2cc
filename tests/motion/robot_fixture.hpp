#pragma once
// Shared setup of the motion tests: shipped robots at half-sitting with the right sole as root.
#include <string>

#include <Eigen/Geometry>

#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/motion/joint_motion.hpp"
#include "contacto/motion/shipped_motions.hpp"
#include "testing/data.hpp"

namespace contacto::motion_testing {

struct RobotSetup {
  ShippedRobot info;
  Model model;
  Eigen::VectorXd half_sitting;
  Eigen::Isometry3d right_sole_pose;

  explicit RobotSetup(const std::string& name)
      : info(shippedRobot(name)),
        model(Model::fromUrdfFile(contacto::testing::robotFile(name, name + ".urdf"))),
        half_sitting(loadPosture(model, contacto::testing::robotFile(name, "halfsitting.yaml"))) {
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation().z() = info.base_height;
    right_sole_pose = linkPoseFromUrdfRoot(model, info.right_sole, half_sitting, base);
  }
  std::string robotDir() const { return contacto::testing::dataDir() + "/robots/" + info.name; }
};

}  // namespace contacto::motion_testing

#include <map>
#include <memory>

#include "contacto/motion/motion_generator.hpp"

namespace contacto::motion_testing {

/// Robots and generated shipped motions, built once per test binary (generation takes ~0.1-0.3 s).
inline const RobotSetup& robot(const std::string& name) {
  static std::map<std::string, std::unique_ptr<RobotSetup>> cache;
  auto& r = cache[name];
  if (!r) r = std::make_unique<RobotSetup>(name);
  return *r;
}

inline const GeneratedMotion& shippedMotion(const std::string& motion_name) {
  static std::map<std::string, std::unique_ptr<GeneratedMotion>> cache;
  auto& g = cache[motion_name];
  if (!g) {
    const RobotSetup& r = robot(motion_name.substr(0, motion_name.find('_')));
    g = std::make_unique<GeneratedMotion>(generateMotion(r.model, shippedMotionSpec(r.model, motion_name, r.robotDir())));
  }
  return *g;
}

}  // namespace contacto::motion_testing
