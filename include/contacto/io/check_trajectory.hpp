#pragma once
/// \file
/// The trajectory part of `contacto check DIR` for a `motion.optimized` run (issue 12): what the
/// solve wrote about the motion itself, recomputed from the output files.
///
///  - torques.csv against a floating-base inverse dynamics of the URDF tree with the contact
///    forces applied, computed here independently of the solver's re-rooted backward pass
///    (model/joint_torques.hpp): every joint's torque is the moment, about its axis, of what the
///    URDF child subtree needs beyond gravity and the contact forces on it (URDF convention: the
///    parent link acts on the child about +axis); q, q', q'' from solution.json's motion spline,
///    contact points and forces from forces.csv;
///  - dense_check.max_joint_limit_violation and max_velocity_limit_ratio: exact extrema of every
///    polynomial piece of the motion spline (no sampling);
///  - max_torque_limit_ratio and max_contact_drift_m at the output times and the interval
///    boundaries (the solve's dense times; between output times the forces come from the f~
///    spline), and from the CSV files alone at the output times (which can only be less extreme);
///  - the CoM goal error, the duration, trajectory_passed, com.csv and the torque limits listed in
///    report.json.
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "contacto/forces/force_evaluation.hpp"
#include "contacto/forces/force_optimization.hpp"
#include "contacto/io/check_outputs.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/trajectory_tolerances.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"

namespace contacto::io {

/// What the trajectory check reads: the rebuilt force problem (model, root, contacts, the motion
/// in real time), the output files already parsed by checkOutputDirectory, and where they are.
struct TrajectoryCheckInput {
  const Scenario* scenario = nullptr;
  const ForceOptimizationInput* input = nullptr;
  ForceEvaluator* evaluator = nullptr;  ///< forces between the output times (solution.json's f~)
  std::vector<std::pair<double, double>> intervals;
  std::vector<double> times;  ///< output times (the rows of the CSV files)
  const nlohmann::json* report = nullptr;
  std::string report_file;
  const CsvTable* forces = nullptr;   ///< forces.csv (its shape already checked)
  const CsvTable* torques = nullptr;  ///< torques.csv as loadSolutionFolder read it (null: absent)
  std::filesystem::path dir;          ///< com.csv is read from here
};

/// Adds the trajectory rows through `add(row, agreement)` (agreement: a file disagrees with the
/// recomputation; otherwise a limit is violated). InputError for a missing or malformed
/// torques.csv / com.csv or report.json field.
void checkTrajectoryOutputs(const TrajectoryCheckInput& in, const std::function<void(CheckRow, bool)>& add,
                            const TrajectoryCheckTolerances& tolerances = {});

/// Joint torques by a floating-base inverse dynamics over the URDF tree (the independent route
/// above): q, q', q'' the joint motion, `points` / `forces` (3 x k, world) the contact points and
/// the forces on the robot, `point_links` the body of each point. Also returns the residual wrench
/// at the URDF root [F; M about the world origin] (zero when the forces satisfy Newton–Euler).
void urdfInverseDynamics(const Model& model, const FixedRoot& root, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                         const Eigen::VectorXd& qdd, const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& forces,
                         const std::vector<std::size_t>& point_bodies, Eigen::VectorXd& tau,
                         Eigen::Matrix<double, 6, 1>* root_residual = nullptr);

}  // namespace contacto::io
