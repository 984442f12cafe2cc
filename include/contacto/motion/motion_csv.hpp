#pragma once
// Joint motions as CSV: header `t,<joint names...>` with optional floating-base columns
// `base.x,base.y,base.z,base.qw,base.qx,base.qy,base.qz` (world pose of the URDF root link), one
// row per sample, times strictly increasing. Loading validates every cell (errors name the file,
// line and column), then fits the joint B-spline; writing samples a motion at a fixed step with
// 17 significant digits (a lossless double round trip) and replaces the file atomically.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/model/model.hpp"
#include "contacto/motion/joint_motion.hpp"
#include "contacto/motion/motion_fit.hpp"

namespace contacto {

/// The seven base column names, in order.
const std::vector<std::string>& motionCsvBaseColumns();

/// Validation options of a CSV read.
struct MotionCsvReadOptions {
  /// Values for joints absent from the file (size nq). Empty: every joint must have a column.
  Eigen::VectorXd default_posture;
  double limit_tolerance = 1e-9;  ///< values may exceed a joint limit by this much (rounding)
  int min_samples = 2;            ///< fewer data rows is an error
};

/// A validated CSV motion: samples on the model's coordinates.
struct MotionCsvData {
  std::string source;                   ///< file name (for messages)
  std::vector<double> times;            ///< shifted so that the first sample is at t = 0
  double time_offset = 0.0;             ///< the first time in the file
  Eigen::MatrixXd q;                    ///< nq x N, Model::jointNames() order
  std::vector<std::string> missing_joints;  ///< joints filled from default_posture
  bool has_base = false;
  std::vector<Eigen::Isometry3d> base_poses;  ///< one per row when has_base
  std::vector<int> lines;               ///< file line (1-based) of each row, for messages
};

/// Parses CSV text (source = name used in messages). InputError "source:line:column: what" for:
/// unknown or duplicate joint columns, a missing `t` first column, an incomplete set of base
/// columns, missing joints (without default_posture), wrong column count, non-numeric or
/// non-finite cells, non-increasing time, values outside joint limits, a non-unit base quaternion,
/// too few samples.
MotionCsvData parseMotionCsv(const Model& model, const std::string& text, const std::string& source,
                             const MotionCsvReadOptions& options = {});
/// Reads and parses a file (InputError if it cannot be opened).
MotionCsvData readMotionCsv(const Model& model, const std::string& path, const MotionCsvReadOptions& options = {});

/// How a CSV becomes a JointMotion.
struct MotionCsvLoadOptions {
  MotionCsvReadOptions read;
  JointSplineOptions spline;
  std::string root_link;  ///< the support link fixed in the world (required)
  /// World pose of root_link; used when the file has no base columns (else the base columns give it).
  bool has_root_pose = false;
  Eigen::Isometry3d root_pose = Eigen::Isometry3d::Identity();
  /// With base columns: how far the root link may move across rows (it must stay fixed).
  double root_position_tolerance = 1e-6;     ///< [m]
  double root_orientation_tolerance = 1e-6;  ///< [rad]
  /// How closely the joint spline must reproduce the samples (knots refined until it does).
  MotionFitTolerance fit;
};

/// A CSV motion with the measured quality of its fit.
struct FittedCsvMotion {
  JointMotion motion;
  MotionFit fit;  ///< fit error before / after refinement (times of the shifted clock, t = 0 first row)
  double time_offset = 0.0;  ///< the file's first time
};

/// Reads, validates and fits a CSV motion (fitMotionSamples: knots refined until options.fit
/// holds). Besides the parse errors: InputError when the base columns make the root link move
/// (naming the line), or when neither base columns nor a root pose are given, or when the fit is
/// ill-posed (too few samples for the control points) or cannot reach the tolerance (naming the
/// worst joint and the file's time).
JointMotion loadMotionCsv(const Model& model, const std::string& path, const MotionCsvLoadOptions& options);
/// Same from parsed data.
JointMotion motionFromCsvData(const Model& model, const MotionCsvData& data, const MotionCsvLoadOptions& options);
/// Same, with the fit error.
FittedCsvMotion fitCsvMotion(const Model& model, const MotionCsvData& data, const MotionCsvLoadOptions& options);
FittedCsvMotion loadFittedMotionCsv(const Model& model, const std::string& path, const MotionCsvLoadOptions& options);

/// Samples `motion` at t = 0, step, 2 step, ... (and T) and writes the CSV atomically, with the
/// base columns (URDF root link pose from the fixed root) when with_base.
void writeMotionCsv(const std::string& path, const Model& model, const JointMotion& motion, double step,
                    bool with_base = true);
/// The same CSV as text.
std::string formatMotionCsv(const Model& model, const JointMotion& motion, double step, bool with_base = true);

}  // namespace contacto
