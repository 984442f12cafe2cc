#include "contacto/io/solve_scenario.hpp"

#include <chrono>
#include <utility>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"
#include "contacto/io/certify_outputs.hpp"
#include "contacto/io/trajectory_figures.hpp"

namespace contacto::io {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

bool ScenarioSolve::solved() const { return result && nlp::isSolved(result->solver.status); }

bool ScenarioSolve::denseCheckPassed() const {
  return result && problem && denseCheckPasses(run.dense, problem->input.model->weight());
}

std::unique_ptr<ScenarioSolve> solveScenario(Scenario scenario, const ScenarioOverrides& overrides,
                                             const SolveScenarioOptions& options) {
  const Clock::time_point start = Clock::now();
  auto solve = std::make_unique<ScenarioSolve>();
  ScenarioSolve& r = *solve;
  r.scenario = std::move(scenario);
  r.overrides = overrides;
  const Scenario& s = r.scenario;
  Clock::time_point t = Clock::now();
  if (s.motion.source == MotionSource::Optimized) {
    // The trajectory optimization gives the motion and the forces together; the force layer's
    // dense check and outputs then run on its splines in real time (io/trajectory_run.hpp).
    r.trajectory.emplace(solveOptimizedMotion(s, options.progress));
    r.problem = std::move(r.trajectory->problem);
    r.result = std::move(r.trajectory->result);
    r.trajectory->problem.reset();  // moved: one owner
    r.trajectory->result.reset();
    r.timings.solve_s = secondsSince(t);
  } else {
    try {
      r.problem.emplace(buildScenarioProblem(s));
    } catch (const NumericError& e) {  // e.g. a motion whose keyframe IK cannot converge: the scenario asks the impossible
      throw InputError(s.path.string() + ": motion: " + e.what());
    }
    r.timings.problem_s = secondsSince(t);
    if (options.stage) options.stage(SolveStage::MotionBuilt, r);
    t = Clock::now();
    try {
      r.result.emplace(optimizeForces(r.problem->input, options.progress));
    } catch (const InputError& e) {
      // The force layer sees contact points and a motion, not the file: say which fields made them.
      throw InputError(s.path.string() + ": contacts (contacts.file, contacts.root, contacts.scale) and " +
                       "robot.base_pose: " + e.what());
    }
    r.timings.solve_s = secondsSince(t);
  }
  const ForceOptimizationInput& input = r.problem->input;

  t = Clock::now();
  r.run.scenario = &r.scenario;
  r.run.overrides = r.overrides;
  r.run.problem = &*r.problem;
  r.run.result = &*r.result;
  r.run.times = outputTimes(input.motion.t0(), input.motion.t1(), s.output.rate);
  {
    ForceEvaluator evaluator(input, r.result->force_spline);
    r.run.dense = denseCheck(evaluator, input, *r.result, r.run.times);
  }
  // The per-instant check (docs/diagnosis.md): whether the motion itself is feasible, so that an
  // unsolved run says why. Its advice depends on the outcome.
  r.diagnosis.emplace(diagnoseFriction(input, r.run.times));
  r.diagnosis->advice = diagnosisAdvice(*r.diagnosis, input, r.solved());
  r.run.diagnosis = &*r.diagnosis;
  r.timings.check_s = secondsSince(t);

  // `certify: true`: the certificate of a solved run goes into report.json (docs/certificate.md).
  if (s.certify.enabled && r.solved()) {
    if (options.stage) options.stage(SolveStage::Certifying, r);
    t = Clock::now();
    r.certificate = certify::certifyContactForces(input, r.result->force_spline, r.result->intervals, certifySettings(s.certify));
    r.run.certificate = certificateJson(*r.certificate);
    if (const auto limits = trajectoryLimits(s)) {  // motion.optimized: its own constraints too
      r.trajectory_certificate = certify::certifyTrajectory(input, r.result->force_spline, r.result->intervals, *limits,
                                                            certifySettings(s.certify).certify);
      addTrajectoryCertificate(*r.run.certificate, *r.trajectory_certificate);
    }
    r.timings.certify_s = secondsSince(t);
  }

  t = Clock::now();
  {
    ForceEvaluator evaluator(input, r.result->force_spline);  // a fresh one, as writeSolveOutputs(dir, run, ...)
    r.tables = sampleOutputs(input, evaluator, r.run.times);
  }
  r.report = makeReport(r.run, r.tables);
  double trajectory_check_s = 0.0;
  if (r.trajectory) {
    const Clock::time_point c = Clock::now();
    addTrajectoryReport(*r.trajectory, r.run.times, r.report);  // the dense trajectory check
    trajectory_check_s = secondsSince(c);
    r.torques = torqueTable(*r.trajectory, r.run.times);
    r.com = comTable(*r.trajectory, r.run.times);
    addTrajectoryFigureReport(*r.trajectory, r.report);
  }
  r.timings.tables_s = secondsSince(t) - trajectory_check_s;
  r.timings.check_s += trajectory_check_s;
  r.timings.total_s = secondsSince(start);
  return solve;
}

ScenarioOutputsWritten writeScenarioOutputs(const std::filesystem::path& dir, const ScenarioSolve& solve,
                                            const std::filesystem::path& scripts_dir, std::optional<bool> figures,
                                            const ExtraOutputs& extra) {
  Scenario scenario = solve.scenario;  // with output.figures as asked
  if (figures) scenario.output.figures = *figures;
  SolveRun run = solve.run;
  run.scenario = &scenario;
  ScenarioOutputsWritten written;
  ExtraOutputs all = extra;
  if (solve.trajectory)
    all = [&](const std::filesystem::path& tmp, nlohmann::json& report) {
      writeFileAtomically(tmp / "torques.csv", [&](std::ostream& out) { writeCsv(out, *solve.torques); });
      writeFileAtomically(tmp / "com.csv", [&](std::ostream& out) { writeCsv(out, *solve.com); });
      // After torques.csv and com.csv, which plot_trajectory.py reads.
      written.trajectory_figures =
          drawTrajectoryFigures(scripts_dir / "plot_trajectory.py", tmp, scenario.output.figures, report);
      if (extra) extra(tmp, report);  // last: e.g. the page then sees every file and the full report
    };
  written.figures = writeSolveOutputs(dir, run, solve.tables, solve.report, scripts_dir / "plot_forces.py", all);
  return written;
}

}  // namespace contacto::io
