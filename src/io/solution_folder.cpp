#include "contacto/io/solution_folder.hpp"

#include <set>

#include "contacto/core/error.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"

namespace contacto::io {

namespace fs = std::filesystem;

namespace {

/// The keys solution.json has (makeSolution); any other is a file contacto did not write.
const std::set<std::string>& solutionKeys() {
  static const std::set<std::string> keys{"format",      "scenario_file", "scenario_dir",  "scenario_yaml",
                                          "overrides",   "root_link",     "root_pose",     "joint_names",
                                          "motion_spline", "force_spline", "intervals",    "output_rate_hz"};
  return keys;
}

Eigen::Isometry3d poseFromJson(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(file + ": root_pose: expected {rotation, translation}");
  const nlohmann::json& R = requireArray(j, "rotation", file, "root_pose");
  if (R.size() != 3) throw InputError(file + ": root_pose.rotation: expected 3 rows");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    T.linear().row(r) = vector3FromJson(R[static_cast<std::size_t>(r)], file + ": root_pose.rotation").transpose();
  T.translation() = vector3FromJson(requireField(j, "translation", file, "root_pose"), file + ": root_pose.translation");
  if (!T.matrix().allFinite() || (T.linear() * T.linear().transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-9)
    throw InputError(file + ": root_pose.rotation: expected a rotation matrix");
  return T;
}

/// The files of an output folder, parsed.
struct OutputFiles {
  fs::path dir;
  std::string report_file, solution_file;
  nlohmann::json report, solution;
  CsvTable forces, trajectory, surface_forces;
  std::optional<CsvTable> torques;
};

OutputFiles readOutputFiles(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": not a directory (expected a `contacto solve` output)");
  OutputFiles f;
  f.dir = dir;
  f.report_file = (dir / "report.json").string();
  f.solution_file = (dir / "solution.json").string();
  f.report = readJson(f.report_file);
  f.solution = readJson(f.solution_file);
  if (!f.report.is_object()) throw InputError(f.report_file + ": expected a JSON object");
  if (!f.solution.is_object()) throw InputError(f.solution_file + ": expected a JSON object");
  if (requireString(f.solution, "format", f.solution_file) != "contacto-solution-1")
    throw InputError(f.solution_file + ": format: expected contacto-solution-1");
  for (auto it = f.solution.begin(); it != f.solution.end(); ++it)
    if (!solutionKeys().count(it.key()))
      throw InputError(f.solution_file + ": " + it.key() + ": unknown field (contacto does not write it)");
  f.forces = readCsv(dir / "forces.csv");
  f.trajectory = readCsv(dir / "trajectory.csv");
  f.surface_forces = readCsv(dir / "surface_forces.csv");
  // symlink_status: a dangling link named torques.csv is still a file the reader must see (and fail on).
  if (fs::exists(fs::symlink_status(dir / "torques.csv"))) f.torques = readCsv(dir / "torques.csv");
  return f;
}

/// The problem rebuilt from solution.json and the scenario it embeds.
struct RebuiltRun {
  Scenario scenario;
  ForceOptimizationInput input;
  BSpline force_spline;
  std::vector<std::pair<double, double>> intervals;
};

RebuiltRun rebuildRunFromFiles(const OutputFiles& f) {
  const nlohmann::json& sol = f.solution;
  const std::string& sp = f.solution_file;
  Scenario scenario = parseScenario(requireString(sol, "scenario_yaml", sp), requireString(sol, "scenario_file", sp),
                                    requireString(sol, "scenario_dir", sp));
  ScenarioOverrides overrides;
  const nlohmann::json& ov = requireField(sol, "overrides", sp);
  if (!ov.is_object()) throw InputError(sp + ": overrides: expected a map");
  for (auto it = ov.begin(); it != ov.end(); ++it)
    if (it.key() != "formulation" && it.key() != "mu") throw InputError(sp + ": overrides." + it.key() + ": unknown field");
  if (ov.contains("formulation")) overrides.formulation = requireString(ov, "formulation", sp, "overrides");
  if (ov.contains("mu")) overrides.mu = requireNumber(ov, "mu", sp, "overrides");
  scenario = applyOverrides(scenario, overrides);
  ScenarioSetup setup = buildScenarioSetup(scenario);
  const std::string root_link = requireString(sol, "root_link", sp);
  if (!setup.model->hasLink(root_link)) throw InputError(sp + ": root_link: not a link of the robot: '" + root_link + "'");
  const Eigen::Isometry3d root_pose = poseFromJson(requireField(sol, "root_pose", sp), sp);
  BSpline motion = splineFromJson(requireField(sol, "motion_spline", sp), sp + ": motion_spline");
  BSpline force_spline = splineFromJson(requireField(sol, "force_spline", sp), sp + ": force_spline");
  if (motion.dimension() != setup.model->nq())
    throw InputError(sp + ": motion_spline: dimension " + std::to_string(motion.dimension()) + ", expected nq = " +
                     std::to_string(setup.model->nq()));
  if (requireField(sol, "joint_names", sp) != nlohmann::json(setup.model->jointNames()))
    throw InputError(sp + ": joint_names: not the joints of " + scenario.robot.urdf.string());
  checkScenarioSizes(scenario, motion.t1() - motion.t0());
  ForceOptimizationInput input = assembleInput(scenario, std::move(setup), std::move(motion), root_link, root_pose);
  if (force_spline.dimension() != input.contacts.reducedDimension())
    throw InputError(sp + ": force_spline: dimension " + std::to_string(force_spline.dimension()) + ", expected 3k - 6 = " +
                     std::to_string(input.contacts.reducedDimension()));
  if (force_spline.t0() != input.motion.t0() || force_spline.t1() != input.motion.t1())
    throw InputError(sp + ": force_spline: its time range is not the motion's");
  std::vector<std::pair<double, double>> intervals;
  for (const nlohmann::json& iv : requireArray(sol, "intervals", sp)) {
    if (!iv.is_array() || iv.size() != 2 || !iv[0].is_number() || !iv[1].is_number())
      throw InputError(sp + ": intervals: expected a list of [t0, t1] pairs");
    const double a = iv[0].get<double>(), b = iv[1].get<double>();
    if (!(a >= input.motion.t0() && a < b && b <= input.motion.t1()))
      throw InputError(sp + ": intervals: [" + std::to_string(a) + ", " + std::to_string(b) +
                       "] is not an interval of the motion's time range");
    intervals.emplace_back(a, b);
  }
  if (scenario.motion.source == MotionSource::Optimized && !intervals.empty()) {
    // The optimized forces' spline has one knot span per interval (io/trajectory_run.cpp), not
    // forces.control_points; the intervals are the trajectory problem's.
    input.settings.force_control_points = force_spline.numControlPoints();
    input.settings.interval_boundaries.clear();
    for (const auto& iv : intervals) input.settings.interval_boundaries.push_back(iv.first);
    input.settings.interval_boundaries.push_back(intervals.back().second);
  }
  return RebuiltRun{std::move(scenario), std::move(input), std::move(force_spline), std::move(intervals)};
}

/// A numerical precondition that fails on the files' numbers (knots out of order, a non-finite
/// control point) is a malformed file, not a bug.
RebuiltRun rebuildRun(const OutputFiles& f) {
  try {
    return rebuildRunFromFiles(f);
  } catch (const NumericError& e) {
    throw InputError(f.solution_file + ": " + e.what());
  }
}

}  // namespace

SolutionFolder loadSolutionFolder(const fs::path& dir) {
  OutputFiles f = readOutputFiles(dir);
  RebuiltRun run = rebuildRun(f);
  std::string status = requireString(f.report, "status", f.report_file);
  return SolutionFolder{.dir = std::move(f.dir),
                        .report_file = std::move(f.report_file),
                        .solution_file = std::move(f.solution_file),
                        .report = std::move(f.report),
                        .solution = std::move(f.solution),
                        .forces = std::move(f.forces),
                        .trajectory = std::move(f.trajectory),
                        .surface_forces = std::move(f.surface_forces),
                        .torques = std::move(f.torques),
                        .status = std::move(status),
                        .scenario = std::move(run.scenario),
                        .input = std::move(run.input),
                        .force_spline = std::move(run.force_spline),
                        .intervals = std::move(run.intervals)};
}

}  // namespace contacto::io
