#pragma once
// The files `contacto solve` writes (docs/scenarios.md, "Outputs"):
//   report.json          status, sizes, timings, contacts, dense check (+ provenance fields)
//   trajectory.csv       t, URDF root link world pose, every non-fixed URDF joint (mimic included)
//   forces.csv           t, per contact point: world position, force on the robot, inward normal
//   surface_forces.csv   t, per contact point: force in its contact surface frame (t1, t2, n)
//   solution.json        what `contacto check` needs to recompute everything exactly
//   scenario.yaml        a copy of the scenario file
//   cone_ratio.png, contact_forces.png   figures (scripts/plot_forces.py), unless disabled/unavailable
// The whole directory is written atomically (writeDirectoryAtomically).
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "contacto/forces/force_evaluation.hpp"
#include "contacto/forces/force_optimization.hpp"
#include "contacto/forces/friction_diagnosis.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/figures.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"

namespace contacto::io {

/// report.json's motion.fit_error of a CSV motion: max_joint_rad, joint, max_base_m, max_base_rad
/// (and when, in the file's clock), the acceleration check, the control points after refinement
/// and the same figures for the requested knots under "initial".
nlohmann::json fitErrorJson(const MotionFit& fit, double time_offset);

/// Uniform times t0, t0 + 1/rate, ... and t1 itself (the last step may be shorter). Each time is
/// computed as t0 + i / rate (no accumulated rounding). NumericError for rate <= 0 or t1 <= t0.
std::vector<double> outputTimes(double t0, double t1, double rate);

/// Column names of trajectory.csv for a model: t, base.x ... base.qz, then the non-fixed URDF joints.
std::vector<std::string> trajectoryColumns(const Model& model);
/// Column names of forces.csv / surface_forces.csv for the given (contact, index) point order.
std::vector<std::string> forceColumns(const std::vector<std::pair<std::string, int>>& points);
std::vector<std::string> surfaceForceColumns(const std::vector<std::pair<std::string, int>>& points);

/// The three CSV tables at `times`.
struct OutputTables {
  CsvTable trajectory, forces, surface_forces;
  std::vector<std::pair<std::string, int>> points;  ///< (contact, index) in column order
};

/// Evaluates the solution at every time (exact functions, no Taylor series).
OutputTables sampleOutputs(const ForceOptimizationInput& input, ForceEvaluator& evaluator,
                           const std::vector<double>& times);

/// Acceptance thresholds of the dense check (the "what it must show").
struct DenseCheckLimits {
  double fed_relative = 1e-9;  ///< max FED residual <= fed_relative * weight
  double min_margin = -1e-6;   ///< min cone margin (N) and min normal force (N) >= this
};
/// True when the check passes the limits for a robot of the given weight (N).
bool denseCheckPasses(const DenseCheck& dc, double weight, const DenseCheckLimits& limits = {});

/// Everything one solve run produced.
struct SolveRun {
  const Scenario* scenario = nullptr;
  ScenarioOverrides overrides;
  const ScenarioProblem* problem = nullptr;
  const ForceOptimizationResult* result = nullptr;
  DenseCheck dense;
  std::vector<double> times;
  const FrictionDiagnosis* diagnosis = nullptr;  ///< the per-instant check (report.json "diagnosis"), if run
  /// report.json `certificate` (io/certify_outputs.hpp), when the scenario asked for one.
  std::optional<nlohmann::json> certificate;
};

/// report.json's "diagnosis": per_instant_feasible, max_instant_mu, t_max_instant_mu,
/// worst_instants, advice, and how it was computed (instants, refined maxima, time).
nlohmann::json diagnosisJson(const FrictionDiagnosis& diagnosis);

/// report.json content (without the "figures" entry).
nlohmann::json makeReport(const SolveRun& run, const OutputTables& tables);
/// solution.json content.
nlohmann::json makeSolution(const SolveRun& run);

/// B-spline <-> JSON ({degree, knots, control_points: list of columns}); InputError naming `what`.
nlohmann::json splineToJson(const BSpline& spline);
BSpline splineFromJson(const nlohmann::json& j, const std::string& what);

/// More files written with the others, before the directory is renamed into place: called with
/// the temporary directory (holding every other output) and report.json's content, which it may
/// extend (e.g. `contacto solve --view`, which adds view.html and report.json's "view").
using ExtraOutputs = std::function<void(const std::filesystem::path& tmp_dir, nlohmann::json& report)>;

/// Writes every output file into `dir` atomically; figures with `plot_script` when
/// scenario.output.figures (a failure to draw them is recorded in report.json, not thrown).
FigureResult writeSolveOutputs(const std::filesystem::path& dir, const SolveRun& run,
                               const std::filesystem::path& plot_script, const ExtraOutputs& extra = {});
/// The same with the tables and report.json's content already computed (sampleOutputs of `run`,
/// makeReport and what a caller added to it, e.g. io::solveScenario's trajectory entries).
FigureResult writeSolveOutputs(const std::filesystem::path& dir, const SolveRun& run, const OutputTables& tables,
                               nlohmann::json report, const std::filesystem::path& plot_script,
                               const ExtraOutputs& extra = {});

}  // namespace contacto::io
