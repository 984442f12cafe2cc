#include "contacto/io/trajectory_run.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <cmath>
#include <string>

#include "contacto/core/cpu_time.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/io/check_trajectory.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/scenario_tracking.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/motion/joint_motion.hpp"

namespace contacto::io {

namespace {

double finiteOrNan(double v) { return std::isfinite(v) ? v : std::nan(""); }

nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

}  // namespace

TrajectorySettings trajectorySettings(const Scenario& s) {
  if (s.motion.source != MotionSource::Optimized) throw LogicError("trajectorySettings: not a motion.optimized scenario");
  const OptimizedMotionParams& p = s.motion.optimized;
  TrajectorySettings t;
  t.intervals = p.intervals;
  t.joint_degree = p.degree;
  t.force_degree = s.forces.degree;
  t.duration = p.duration;
  t.duration_free = p.duration_free;
  t.duration_min = p.duration_min;
  t.duration_max = p.duration_max;
  t.weight_duration = p.weight_duration;
  t.com_offset = p.com_offset;
  t.com_tolerance = p.com_tolerance;
  t.drift_tolerance = p.contact_drift;
  t.limits.positions = p.position_limits;
  t.limits.velocities = p.velocity_limits;
  t.limits.torques = p.torque_limits;
  t.limits.velocity_scale = p.velocity_scale;
  t.limits.torque_scale = p.torque_scale;
  t.limit_method = p.limit_method == "hull" ? TrajectoryLimitMethod::ConvexHull : TrajectoryLimitMethod::Exact;
  t.friction = s.constraints.friction == "pyramid" ? FrictionModel::Pyramid : FrictionModel::ExactCone;
  t.weight_force = p.weight_force;
  t.weight_torque = p.weight_torque;
  t.weight_jerk = p.weight_jerk;
  t.exchange.max_rounds = p.max_rounds;
  // constraints.formulation continuous-critical: a cut at every critical point of each violated model.
  if (s.constraints.formulation == "continuous-critical") t.exchange.rule = sip::ExchangeRule::EveryCriticalPoint;
  // sampled / hull: fixed rows in one NLP (trajectory/trajectory_formulation.hpp), S samples per interval.
  t.formulation = parseFormulation(s.constraints.formulation);
  t.samples_per_interval = s.constraints.samples_per_interval;
  t.friction_margin = s.constraints.margin;  // N, as the force problem's rows
  t.start_from_reference = p.initial_guess == "reference";
  t.solver = solverSettings(s);  // its Hessian mode follows t.hessian (optimizeTrajectory)
  t.solver.mu_strategy = nlp::MuStrategy::Adaptive;
  t.hessian = s.solver.hessian == "limited-memory" ? TrajectoryHessian::LimitedMemory : TrajectoryHessian::GaussNewton;
  if (const char* h = std::getenv("CONTACTO_TRAJ_HESSIAN"); h && std::string_view(h) == "differences")  // EXPERIMENT
    t.hessian = TrajectoryHessian::ExactByDifferences;
  return t;
}

TrajectoryRun solveOptimizedMotion(const Scenario& s, const nlp::ProgressCallback& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = threadCpuSeconds();
  ScenarioSetup base = buildScenarioSetup(s);
  const Model& model = *base.model;
  const ContactSurface& rootSurface = base.contacts.root();
  const Eigen::Isometry3d rootPose =
      linkPoseFromUrdfRoot(model, rootSurface.link, base.reference_posture, s.robot.base_pose);
  TrajectoryRun run;
  TrajectorySettings settings = trajectorySettings(s);
  settings.tracking = trackingSettings(s, model, FixedRoot(model, rootSurface.link, rootPose), base.reference_posture);
  try {
    run.setup = std::make_shared<TrajectorySetup>(model, FixedRoot(model, rootSurface.link, rootPose), base.contacts,
                                                  base.reference_posture, settings);
  } catch (const InputError& e) {
    throw InputError(s.path.string() + ": motion.optimized: " + e.what());
  }
  const double motionTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu1 = threadCpuSeconds();
  run.trajectory = optimizeTrajectory(run.setup, progress);
  const double cpu2 = threadCpuSeconds();
  const double T = run.trajectory.duration;
  // The optimized motion and forces in real time, as a force problem and its result.
  BSpline motion = realTimeSpline(*run.trajectory.q, T);
  base.settings.force_degree = settings.force_degree;
  base.settings.force_control_points = run.trajectory.ftilde->numControlPoints();
  base.settings.interval_boundaries.clear();
  for (double c : run.setup->cuts) base.settings.interval_boundaries.push_back(c * T);
  Eigen::VectorXd qref = base.reference_posture;
  ForceOptimizationInput input{base.model, rootSurface.link, rootPose, base.contacts, std::move(motion), base.settings,
                               base.solver};
  // Every field named (-Wmissing-field-initializers): an optimized motion is neither generated
  // from a motion section nor fitted to a CSV file.
  run.problem.emplace(ScenarioProblem{.input = std::move(input),
                                      .reference_posture = std::move(qref),
                                      .generated = std::nullopt,
                                      .csv_fit = std::nullopt,
                                      .csv_time_offset = 0.0,
                                      .motion_time_s = motionTime});
  ForceOptimizationResult& r =
      run.result.emplace(ForceOptimizationResult{run.trajectory.exchange.solver, realTimeSpline(*run.trajectory.ftilde, T)});
  for (std::size_t i = 0; i + 1 < run.setup->cuts.size(); ++i)
    r.intervals.emplace_back(run.setup->cuts[i] * T, run.setup->cuts[i + 1] * T);
  r.variables = static_cast<int>(run.trajectory.exchange.x.size());
  r.constraints = static_cast<int>(run.trajectory.exchange.constraints);
  r.setup_time_s = run.trajectory.setup_time_s + motionTime;
  r.solve_time_s = run.trajectory.exchange.solve_time_s;
  // CPU time of this thread (comparable with docs/benchmarks.md): the scenario and TrajectorySetup,
  // then optimizeTrajectory whole (its short setup, every round and scan).
  r.setup_cpu_time_s = cpu1 - cpu0;
  r.solve_cpu_time_s = cpu2 - cpu1;
  r.strategy = ContinuousStrategy::Exchange;
  r.exchange_rounds = run.trajectory.exchange.rounds;
  return run;
}

CsvTable torqueTable(const TrajectoryRun& run, const std::vector<double>& times) {
  const TrajectorySetup& s = *run.setup;
  const double T = run.trajectory.duration;
  CsvTable torques;
  torques.columns.push_back("t");
  for (const std::string& j : s.model.jointNames()) torques.columns.push_back(j);
  torques.values.resize(static_cast<Eigen::Index>(times.size()), s.nq + 1);
  for (std::size_t i = 0; i < times.size(); ++i) {
    const TrajectorySample x =
        evaluateTrajectory(s.model, s.root, s.contacts, *run.trajectory.q, *run.trajectory.ftilde, T, times[i]);
    torques.values(static_cast<Eigen::Index>(i), 0) = times[i];
    torques.values.row(static_cast<Eigen::Index>(i)).tail(s.nq) = x.tau.transpose();
  }
  return torques;
}

void addTrajectoryReport(TrajectoryRun& run, const std::vector<double>& times, nlohmann::json& report) {
  const TrajectorySetup& s = *run.setup;
  const double T = run.trajectory.duration;
  std::vector<double> dense = times;
  for (double c : s.cuts) dense.push_back(std::min(T, c * T));
  const TrajectoryCheck c = checkTrajectory(s.model, s.root, s.contact_set, s.contacts, *run.trajectory.q,
                                            *run.trajectory.ftilde, T, dense, s.settings.limits);
  Data<double> d(s.model);
  forwardKinematics(s.model, s.root, d, run.trajectory.q->evaluate(1.0));
  const Eigen::Vector3d comEnd = centerOfMass(s.model, d);
  const double comError = (comEnd - s.com_target).cwiseAbs().maxCoeff();
  const TrajectoryCheckTolerances& tol = run.tolerances;
  const bool passed = c.max_joint_limit_violation <= tol.joint_limit && c.max_velocity_limit_ratio <= tol.ratio_limit &&
                      c.max_torque_limit_ratio <= tol.ratio_limit &&
                      c.max_contact_drift_m <= s.settings.drift_tolerance * (1.0 + tol.drift_relative) &&
                      comError <= s.settings.com_tolerance + tol.com_relaxation;
  run.check = c;
  run.check_passed = passed;
  run.com_goal_error = comError;
  nlohmann::json& dc = report["dense_check"];
  dc["max_joint_limit_violation"] = number(c.max_joint_limit_violation);
  dc["joint_limit_joint"] = c.joint_limit_joint;
  dc["max_velocity_limit_ratio"] = number(c.max_velocity_limit_ratio);
  dc["velocity_joint"] = c.velocity_joint;
  dc["max_torque_limit_ratio"] = number(c.max_torque_limit_ratio);
  dc["torque_joint"] = c.torque_joint;
  dc["torque_time_s"] = c.torque_time;
  dc["max_contact_drift_m"] = number(c.max_contact_drift_m);
  dc["drift_surface"] = c.drift_surface;
  dc["contact_drift_limit_m"] = s.settings.drift_tolerance;
  dc["com_goal_error_m"] = number(comError);
  dc["trajectory_passed"] = passed;
  dc["passed"] = dc["passed"].get<bool>() && passed;
  nlohmann::json& m = report["motion"];
  m["source"] = "optimized";
  m.erase("file");
  m["optimized_duration_s"] = T;
  m["duration_free"] = s.settings.duration_free;
  if (s.settings.duration_free) {
    m["duration_bounds_s"] = {s.settings.duration_min, s.settings.duration_max};
    m["initial_duration_s"] = s.settings.duration;
  }
  m["intervals"] = s.intervalCount();
  nlohmann::json t;
  t["families"] = run.trajectory.family_names;
  t["formulation"] = toString(s.settings.formulation);
  if (s.settings.formulation == ConstraintFormulation::Sampled) t["samples_per_interval"] = s.settings.samples_per_interval;
  t["exchange_rounds"] = run.trajectory.exchange.rounds;
  t["iterations"] = run.trajectory.exchange.solver.iterations;
  t["joint_limits"] = s.settings.limit_method == TrajectoryLimitMethod::Exact
                          ? "exact (polynomial families through the exchange)"
                          : "convex hull (control points)";
  t["hessian"] = s.settings.hessian == TrajectoryHessian::GaussNewton
                     ? "gauss-newton (cost; exact for f~ and the jerk; constraint curvature neglected)"
                 : s.settings.hessian == TrajectoryHessian::ExactByDifferences
                     ? "exact by differences (joint columns: forward differences of the exact gradients of the cost and the rows)"
                     : "limited-memory (L-BFGS)";
  t["com_target"] = {s.com_target.x(), s.com_target.y(), s.com_target.z()};
  t["com_end"] = {comEnd.x(), comEnd.y(), comEnd.z()};
  nlohmann::json margins = nlohmann::json::array();
  for (double w : run.trajectory.exchange.worst_margins) margins.push_back(number(finiteOrNan(w)));
  t["worst_taylor_margins"] = margins;
  report["trajectory"] = t;
}

std::string TrajectoryRun::trajectoryLine() const {
  if (!check) return "not checked";
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "T = %.4g s, %d exchange rounds; joint limit violation %.3g, max velocity ratio %.4f (%s), max torque "
                "ratio %.4f (%s), contact drift %.3g m, CoM goal error %.3g m: %s",
                trajectory.duration, trajectory.exchange.rounds, check->max_joint_limit_violation,
                check->max_velocity_limit_ratio, check->velocity_joint.c_str(), check->max_torque_limit_ratio,
                check->torque_joint.c_str(), check->max_contact_drift_m, com_goal_error, check_passed ? "passed" : "FAILED");
  return buf;
}

}  // namespace contacto::io
