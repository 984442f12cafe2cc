#pragma once
// A shipped robot standing in half-sitting on both soles (root: the right sole's link, mu 0.7),
// the start of the trajectory tests' and benchmarks' motions (squat, sway).
#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"
#include "data.hpp"

namespace contacto::testing {

struct StandingRobot {
  /// name: "hrp2" or "jvrc1" (data/robots/<name>/).
  explicit StandingRobot(const std::string& name)
      : model(Model::fromUrdfFile(robotFile(name, name + ".urdf"))),
        q0(loadPosture(model, robotFile(name, "halfsitting.yaml"))),
        root_link(name == "hrp2" ? "RLEG_LINK5" : "R_ANKLE_P_S") {
    ContactSetOptions o;
    o.mu = 0.7;
    o.root = "RightFoot";
    contacts = std::make_unique<ContactSet>(loadContactSet(robotFile(name, "contacts.yaml"), o));
    // Base heights of half-sitting with the soles on the floor z = 0.
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation().z() = name == "hrp2" ? 0.648702 : 0.8275;
    root_pose = linkPoseFromBase(model, model.linkIndex(root_link), base, q0);
  }
  /// The trajectory problem of this robot from half-sitting with settings s.
  std::shared_ptr<TrajectorySetup> setup(const TrajectorySettings& s) const {
    return std::make_shared<TrajectorySetup>(model, FixedRoot(model, root_link, root_pose), *contacts, q0, s);
  }
  Model model;
  Eigen::VectorXd q0;
  std::string root_link;
  std::unique_ptr<ContactSet> contacts;
  Eigen::Isometry3d root_pose;
};

/// A point near the trajectory problem's start with every variable moved, so that no row sits at a
/// special value (the derivative tests' evaluation point).
inline Eigen::VectorXd perturbedStart(const TrajectoryEvaluation& e) {
  Eigen::VectorXd x = e.initialPoint();
  const Eigen::Index nQ = e.setup().jointVariables();
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += (i < nQ ? 0.02 : 0.05) * std::sin(1.7 * static_cast<double>(i) + 0.3);
  return x;
}

}  // namespace contacto::testing
