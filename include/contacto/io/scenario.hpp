#pragma once
// A scenario file (YAML) as plain, validated data: robot, contacts, motion, force splines,
// constraint formulation, intervals, solver options, outputs. Format: docs/scenarios.md.
// Loading checks every field's type and range and rejects unknown keys; checks that need the
// robot model or the motion (link names, root collinearity, knots) happen in buildScenarioProblem
// (scenario_problem.hpp), with messages naming the same field paths.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace contacto::io {

/// robot: the URDF, the reference posture and the world pose of the URDF root link in that posture.
struct ScenarioRobot {
  std::filesystem::path urdf;     ///< absolute (resolved relative to the scenario file)
  std::filesystem::path posture;  ///< joint-name -> angle YAML (model layer's posture format)
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  ///< URDF root link, reference posture
};

/// contacts: which surfaces of a contacts file, the fixed root, friction.
struct ScenarioContacts {
  std::filesystem::path file;
  std::vector<std::string> surfaces;         ///< empty: every surface of the file, file order
  std::string root;                          ///< name of the fixed root surface
  std::optional<double> mu;                  ///< one coefficient for every surface ...
  std::map<std::string, double> surface_mu;  ///< ... or one per surface (then every used surface has one)
  double scale = 1.0;                        ///< scaling of the soles about their centroid
  /// mu of a surface (surface_mu entry, else the global mu); nullopt if none is given.
  std::optional<double> muOf(const std::string& surface) const;
};

enum class MotionSource { Generated, Csv, Optimized };

/// motion.generated: parameters of the motion layer's generator (MotionSpec). The root link and
/// the links held 6D are the contact surfaces' links (root first).
struct GeneratedMotionParams {
  std::string kind;  ///< "lower_com", "single_support_lower_com", "sway_com"
  double duration = 2.2;
  double com_offset = -0.10;
  double sway_frequency = 1.0;
  double sway_ramp = 1.0;
  std::string wrist_link;   ///< single_support_lower_com: link whose orientation is held
  std::string lifted_link;  ///< single_support_lower_com: free foot, lifted by foot_lift
  double foot_lift = 0.05;
  std::optional<Eigen::Vector3d> support_point;  ///< in the root link frame; default: the root sole's centroid
  int control_points = 16;
  int degree = 5;
  double keyframe_step = 0.01;
  double posture_weight = 1e-2;
  std::vector<std::pair<std::string, double>> posture_weights;  ///< per-joint weights of the posture task
};

/// motion.csv: a joint trajectory file (trajectory.csv's format), fitted by a B-spline.
struct CsvMotionParams {
  std::filesystem::path file;
  int degree = 5;
  int control_points = 0;       ///< 0: one knot span per span_duration
  double span_duration = 0.2;
  double tolerance = 1e-4;        ///< fit: max joint error [rad], base position [m] and orientation [rad]
  int max_control_points = 2000;  ///< fit: cap of the automatic knot refinement
};

struct ScenarioMotion;

/// motion.optimized.goals.poses[i]: a link point's pose at a time (io/scenario_tracking.hpp).
struct PoseGoalParams {
  std::string link;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< in the link frame [m]
  double time = 0.0;                                ///< [s], in [0, duration]
  std::optional<Eigen::Vector3d> position;          ///< world target [m] ...
  std::optional<Eigen::Vector3d> offset;            ///< ... or the point's start position + offset
  std::optional<Eigen::Quaterniond> orientation;    ///< world target of the link frame (w, x, y, z)
  double position_tolerance = 1e-3;                 ///< [m] per axis
  double orientation_tolerance = 1e-2;              ///< [rad] per rotation-vector component
};

/// motion.optimized: the motion is a variable of the trajectory optimization (docs/scenarios.md,
/// trajectory_problem.hpp); the initial guess is the reference posture held still.
struct OptimizedMotionParams {
  double duration = 2.2;          ///< T [s]: fixed, or the initial value of a free duration
  /// duration: {initial, min, max}: T is a variable in [duration_min, duration_max].
  bool duration_free = false;
  double duration_min = 0.0, duration_max = 0.0;
  double weight_duration = 0.0;   ///< weights.duration: w_T of the cost w_T T [1/s] (free duration)
  int intervals = 11;             ///< knot spans of the joint and force splines (= intervals)
  int degree = 5;                 ///< joint spline degree
  Eigen::Vector3d com_offset = Eigen::Vector3d::Zero();  ///< goal: CoM(T) - CoM(0) [m]
  double com_tolerance = 1e-3;    ///< [m] per axis
  double contact_drift = 1e-4;    ///< [m] non-root surfaces held within this, per axis
  bool position_limits = true, velocity_limits = true, torque_limits = true;
  double velocity_scale = 1.0, torque_scale = 1.0;  ///< limit = scale * URDF limit
  std::string limit_method = "exact";  ///< joint position / velocity limits: exact (families) or hull
  double weight_force = 1.0, weight_torque = 0.1, weight_jerk = 1e-4;
  int max_rounds = 30;            ///< exchange rounds
  /// The reference of the cost w_ref int |q - q_ref|^2 (weights.reference > 0): "none", "posture"
  /// (the robot's posture held still) or "motion" (reference: {generated: ...} or {csv: ...}).
  std::string reference = "none";
  std::shared_ptr<const ScenarioMotion> reference_motion;
  double weight_reference = 0.0;
  std::vector<PoseGoalParams> pose_goals;
  /// initial_guess: "posture" (held still) or "reference" (the reference motion's values at the
  /// joint spline's Greville abscissae; needs a reference motion).
  std::string initial_guess = "posture";
};

struct ScenarioMotion {
  MotionSource source = MotionSource::Generated;
  GeneratedMotionParams generated;
  CsvMotionParams csv;
  OptimizedMotionParams optimized;
};

/// forces: the f~ B-splines.
struct ScenarioForces {
  int degree = 3;
  int control_points = 20;
  double regularization = 0.0;
};

/// constraints: formulation and friction model.
struct ScenarioConstraints {
  std::string formulation = "continuous-min";  ///< continuous-min, continuous-critical, sampled, hull
  int samples_per_interval = 1;                ///< sampled only
  std::string friction = "cone";               ///< cone, pyramid
  int taylor_order = 5;                        ///< K in [3, 7]
  std::string strategy = "exchange";           ///< continuous formulations: exchange, direct
  double margin = 1e-3;                        ///< N: mu f_n - |f_t| >= margin (ForceProblemSettings::constraint_margin)
};

/// intervals: automatic (knots, subdivided to max_length) or fixed boundaries.
struct ScenarioIntervals {
  double max_length = 0.2;
  std::vector<double> boundaries;  ///< empty: automatic; else t_0 = 0 < t_1 < ... < t_N = T
};

/// solver: IPOPT options.
struct ScenarioSolver {
  double tolerance = 1e-8;
  double acceptable_tolerance = 1e-6;
  int max_iterations = 3000;
  double time_limit = 300.0;  ///< s (IPOPT max_cpu_time)
  int print_level = 0;
  std::string hessian = "exact";  ///< exact, limited-memory
};

/// output: sampling rate of the CSV files and the dense check, figures.
struct ScenarioOutput {
  double rate = 1000.0;  ///< Hz
  bool figures = true;
};

/// `certify:` true | false | {enabled, order, max_depth, fed_relative}: run the certificate
/// (docs/certificate.md) after a successful solve; report.json gets `certificate`.
struct ScenarioCertify {
  bool enabled = false;
  int order = 5;              ///< K of the certificate's Taylor models (3..7)
  int max_depth = 6;          ///< bisection depth
  double fed_relative = 1e-9; ///< Newton–Euler residual bound, fraction of the weight
};

struct Scenario {
  std::filesystem::path path;  ///< the scenario file (absolute)
  std::string name;            ///< default: the file's stem
  std::string description;
  ScenarioRobot robot;
  ScenarioContacts contacts;
  ScenarioMotion motion;
  ScenarioForces forces;
  ScenarioConstraints constraints;
  ScenarioIntervals intervals;
  ScenarioSolver solver;
  ScenarioOutput output;
  ScenarioCertify certify;
};

/// Reads and validates a scenario file. InputError "<file>: <field.path>: <what was expected>, got
/// <value> (line L)" for a missing file, malformed YAML, unknown keys, wrong types or ranges, and
/// referenced files that do not exist.
Scenario loadScenario(const std::filesystem::path& path);

/// Same from YAML text; relative paths are resolved against `base_dir`; `file` names it in messages.
Scenario parseScenario(const std::string& yaml, const std::string& file, const std::filesystem::path& base_dir);
/// The sizes that follow from the motion's duration (interval count = duration / intervals.max_length,
/// output samples = output.rate x duration) within io/input_limits.hpp; InputError naming the field.
/// parseScenario checks them for generated motions; CSV motions once their duration is known.
void checkScenarioSizes(const Scenario& scenario, double duration);

/// Accepted values (for docs and the CLI's --formulation).
const std::vector<std::string>& formulationNames();
const std::vector<std::string>& motionKindNames();

}  // namespace contacto::io
