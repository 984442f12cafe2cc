#pragma once
/// \file
/// `motion.optimized` scenarios (docs/scenarios.md): the trajectory optimization of the motion and
/// the forces together (trajectory_problem.hpp), and what it adds to the solve outputs:
/// torques.csv, report.json's "trajectory" (the exact dense check of the limits and the drift, the
/// duration, rounds). The force outputs (trajectory.csv, forces.csv, the friction / Newton–Euler
/// dense check) are the force pipeline's, run on the optimized splines in real time.
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "contacto/io/csv.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"

namespace contacto::io {

struct TrajectoryRun {
  std::shared_ptr<TrajectorySetup> setup;
  TrajectoryResult trajectory;
  /// The optimized motion as a force problem (motion = Q in real time) and the optimized forces as
  /// its result (force_spline = f~ in real time): the force layer's outputs and dense check apply.
  std::optional<ScenarioProblem> problem;
  std::optional<ForceOptimizationResult> result;
  /// Filled by addTrajectoryReport: the dense trajectory check and whether it passed.
  std::optional<TrajectoryCheck> check;
  bool check_passed = false;
  double com_goal_error = 0.0;
  /// One line for the CLI: duration, rounds, the dense trajectory check (after addTrajectoryReport).
  std::string trajectoryLine() const;
};

/// The trajectory settings of a scenario with motion.optimized (InputError naming fields).
TrajectorySettings trajectorySettings(const Scenario& scenario);

/// Builds and solves (progress per IPOPT iteration), then evaluates the dense trajectory check at `rate`.
TrajectoryRun solveOptimizedMotion(const Scenario& scenario, const nlp::ProgressCallback& progress = {});

/// torques.csv's table at `times`: t, one column per independent joint (Model::jointNames order,
/// URDF sign convention), the joint torques of the optimized motion and forces.
CsvTable torqueTable(const TrajectoryRun& run, const std::vector<double>& times);

/// report.json's trajectory entries: the dense trajectory check (at `times` and the interval cuts)
/// into "dense_check" (and its "passed"), "motion" (source, optimized duration, intervals) and
/// "trajectory" (families, rounds, Hessian, CoM goal, Taylor margins); keeps the check in `run`.
void addTrajectoryReport(TrajectoryRun& run, const std::vector<double>& times, nlohmann::json& report);

}  // namespace contacto::io
