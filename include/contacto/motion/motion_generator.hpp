#pragma once
// Kinematic test motions (paper Sec. V): keyframes along a minimum-jerk CoM profile, each solved by
// the whole-body IK warm-started from the previous one, fitted by a joint B-spline (degree 5,
// uniform knots), then checked densely on the fitted spline.
//   LowerCom               double support from the reference posture: root = one sole, the other
//                          sole held 6D, CoM xy held, CoM z lowered by com_offset (< 0) (Fig. 3)
//   SingleSupportLowerCom  first a single-support posture by IK (CoM over the root sole's centre,
//                          the free foot lifted by foot_lift), then the CoM lowered while the wrist
//                          orientation is held (Fig. 2)
//   SwayCom                double support, CoM moved sideways by com_offset * w(t) sin(2 pi f t),
//                          w a minimum-jerk on/off window (starts and stops at rest)
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/model/model.hpp"
#include "contacto/motion/constrained_least_squares.hpp"
#include "contacto/motion/joint_motion.hpp"

namespace contacto {

enum class MotionKind { LowerCom, SingleSupportLowerCom, SwayCom };

/// "lower_com", "single_support_lower_com", "sway_com".
const char* toString(MotionKind kind);
/// Inverse of toString; InputError naming the accepted values otherwise.
MotionKind motionKindFromString(const std::string& name);

/// Everything that defines a generated motion (plain data: a scenario file can fill it).
struct MotionSpec {
  std::string name;                    ///< e.g. "hrp2_lower_com"
  MotionKind kind = MotionKind::LowerCom;
  double duration = 2.2;               ///< T [s]
  /// LowerCom / SingleSupportLowerCom: CoM height change [m] (negative = down);
  /// SwayCom: lateral amplitude [m] along world y.
  double com_offset = -0.10;
  double sway_frequency = 1.0;         ///< SwayCom [Hz]
  double sway_ramp = 1.0;              ///< SwayCom: duration of the on / off windows [s]
  std::string root_link;               ///< support sole fixed in the world (kinematic root)
  std::vector<std::string> held_links;  ///< other links held 6D at their initial pose (e.g. the other sole)
  std::string wrist_link;              ///< SingleSupportLowerCom: link whose orientation is held ("" = none)
  std::string lifted_link;             ///< SingleSupportLowerCom: the free foot lifted by foot_lift (also held)
  double foot_lift = 0.05;             ///< [m]
  Eigen::Vector3d support_point = Eigen::Vector3d::Zero();  ///< SingleSupport: CoM xy goes over this root-link point
  Eigen::VectorXd reference_posture;   ///< half-sitting (size nq): start and posture regularization
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  ///< URDF root link pose at the reference posture
  int control_points = 16;             ///< of the joint B-spline (uniform knots: control_points - degree spans)
  int degree = 5;
  double keyframe_step = 0.01;         ///< IK keyframe spacing [s]
  double posture_weight = 1e-2;        ///< weight of the posture regularization (soft)
  /// Per-joint multipliers of the posture weight (joint name -> factor, others 1): e.g. a stiffer
  /// torso so that the legs, not a chest joint running into its limit, lower the CoM.
  std::vector<std::pair<std::string, double>> joint_posture_weights;
  double joint_limit_margin = 0.01;    ///< keyframes stay this far inside joint limits [rad] (fit overshoot)
  double check_rate = 1000.0;          ///< dense check sampling rate [Hz] (>= 1 kHz)
};

/// Worst drift of one held body along the fitted motion.
struct HeldBodyDrift {
  std::string link;
  double position = 0.0;     ///< max |p(t) - p_0| [m]
  double orientation = 0.0;  ///< max angle of R(t) R_0^T [rad]
  bool orientation_only = false;  ///< the wrist task: only orientation is held
};

/// Dense check of a fitted motion (every 1/check_rate s on [0, T], end points included).
struct MotionCheck {
  std::vector<HeldBodyDrift> held;
  double max_position_drift = 0.0;     ///< over the held bodies [m]
  double max_orientation_drift = 0.0;  ///< over the held bodies [rad]
  double max_com_error = 0.0;          ///< |c(t) - c_ref(t)| over the constrained axes [m]
  double max_joint_limit_violation = 0.0;  ///< max amount by which q(t) leaves its limits (0 = inside)
  int samples = 0;
};

/// The CoM reference of a motion: value and first two time derivatives (world frame).
struct ComProfile {
  Eigen::Vector3d initial = Eigen::Vector3d::Zero();
  std::function<std::array<Eigen::Vector3d, 3>(double)> at;  ///< t -> {c, c', c''}
  std::array<bool, 3> axes{true, true, true};               ///< constrained axes
};

/// A generated motion with its provenance and quality figures.
struct GeneratedMotion {
  MotionSpec spec;
  JointMotion motion;
  ComProfile com;
  std::vector<double> keyframe_times;
  Eigen::MatrixXd keyframes;        ///< nq x K IK solutions
  int total_ik_iterations = 0;
  double max_keyframe_error = 0.0;  ///< worst hard-task error over the keyframes [m or rad]
  /// Held-link world poses at t = 0 (targets of the held tasks), wrist included.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> held_targets;
  MotionCheck check;
};

/// Generates the motion. Throws InputError for an inconsistent spec (unknown link, posture size,
/// duration <= 0, ...) and NumericError when a keyframe IK does not converge (the message names the
/// keyframe time, the status and the residuals): a motion is never built from a failed keyframe.
GeneratedMotion generateMotion(const Model& model, const MotionSpec& spec, const IkSettings& settings = {});

/// Dense check of any joint motion against held link poses (position + orientation, or
/// orientation only for `orientation_only` names) and a CoM profile (empty `com.at` skips it).
MotionCheck checkMotion(const Model& model, const JointMotion& motion,
                        const std::vector<std::pair<std::string, Eigen::Isometry3d>>& held,
                        const std::vector<std::string>& orientation_only, const ComProfile& com, double rate);

}  // namespace contacto
