#pragma once
// The motions shipped in data/motions/ (docs/motion.md, data/motions/README.md): the paper's two
// examples (Sec. V: CoM lowering in double support, Fig. 3; in single support with the right
// wrist's orientation held, Fig. 2) and a 1 Hz lateral CoM sway, on HRP-2 and JVRC-1.
#include <string>
#include <vector>

#include "contacto/model/model.hpp"
#include "contacto/motion/motion_generator.hpp"

namespace contacto {

/// Robot-specific names and numbers the shipped motions need (from data/robots/<robot>/).
struct ShippedRobot {
  std::string name;            ///< "hrp2", "jvrc1"
  std::string urdf_root_link;  ///< BODY, base_link
  double base_height = 0.0;    ///< URDF root height at half-sitting (halfsitting.yaml header)
  std::string right_sole, left_sole, right_wrist;
  Eigen::Vector3d right_sole_centre = Eigen::Vector3d::Zero();  ///< centre of the contacts.yaml corners, link frame
  std::vector<std::pair<std::string, double>> posture_weights;  ///< MotionSpec::joint_posture_weights
  double sway_amplitude = 0.0;  ///< lateral CoM amplitude of the 1 Hz sway [m] (CoP peak well inside the soles)
};

/// "hrp2" or "jvrc1"; InputError otherwise.
ShippedRobot shippedRobot(const std::string& name);

/// The names of the shipped motions: "<robot>_lower_com", "<robot>_single_support_lower_com", "<robot>_sway_com".
std::vector<std::string> shippedMotionNames();

/// The spec of a shipped motion on `model` (loaded from data/robots/<robot>/<robot>.urdf), with the
/// half-sitting posture read from `robot_dir`/halfsitting.yaml. InputError for an unknown name.
MotionSpec shippedMotionSpec(const Model& model, const std::string& motion_name, const std::string& robot_dir);

/// The spec of kind `kind` for `robot`, with the reference posture given (size nq).
MotionSpec shippedMotionSpec(const ShippedRobot& robot, MotionKind kind, const Eigen::VectorXd& half_sitting);

}  // namespace contacto
