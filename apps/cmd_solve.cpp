// `contacto solve SCENARIO.yaml --out DIR [--quiet|--verbose] [--formulation F] [--mu X]`:
// loads and validates a scenario, builds its motion, optimizes the contact forces with IPOPT
// (progress per iteration on stderr), runs the dense check and writes the output directory
// atomically (docs/scenarios.md). Exit codes (command.hpp): 0 solved, 3 infeasible, 4 iteration /
// time limit, 5 other solver failure, 2 bad input, 6 solved but `certify: true` and not certified.
// Unsolved runs still write their outputs.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "install_paths.hpp"
#include "output_folder_option.hpp"
#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"
#include "contacto/io/certify_outputs.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "diagnosis_report.hpp"
#include "contacto/io/trajectory_figures.hpp"
#include "contacto/io/trajectory_run.hpp"
#include "contacto/viewer/html_page.hpp"
#include "contacto/viewer/view_data.hpp"

namespace contacto::cli {
namespace {

namespace fs = std::filesystem;

struct SolveOptions {
  std::string scenario, out, formulation;
  double mu = 0.0;
  bool mu_given = false, formulation_given = false;  // given on the command line (even as 0 or "")
  bool quiet = false, verbose = false, no_figures = false, view = false;
};

fs::path plotScript() {
  if (const char* d = std::getenv("CONTACTO_SCRIPTS_DIR"); d && *d) return fs::path(d) / "plot_forces.py";
  return shippedScriptsDir() / "plot_forces.py";
}

int exitCodeFor(SolverStatus status) {
  switch (status) {
    case SolverStatus::Solved:
    case SolverStatus::SolvedToAcceptableLevel:
      return kExitSolved;
    case SolverStatus::Infeasible:
      return kExitInfeasible;
    case SolverStatus::IterationLimit:
    case SolverStatus::TimeLimit:
      return kExitIterationLimit;
    default:
      return kExitSolverFailure;
  }
}

int runSolve(const SolveOptions& o) {
  validateOutOption(o.out, {o.scenario});
  io::ScenarioOverrides overrides;
  if (o.formulation_given) overrides.formulation = o.formulation;
  if (o.mu_given) overrides.mu = o.mu;
  io::Scenario scenario = io::applyOverrides(io::loadScenario(o.scenario), overrides);
  if (o.no_figures) scenario.output.figures = false;
  if (o.verbose && scenario.solver.print_level == 0) scenario.solver.print_level = 5;
  if (!o.quiet)
    std::fprintf(stderr, "contacto solve: %s: building the problem (robot, contacts, motion)\n", scenario.name.c_str());

  const bool optimized = scenario.motion.source == io::MotionSource::Optimized;
  std::optional<io::ScenarioProblem> problem;
  if (!optimized) try {
      problem.emplace(io::buildScenarioProblem(scenario));
    } catch (const NumericError& e) {  // e.g. a motion whose keyframe IK cannot converge: the scenario asks the impossible
      throw InputError(scenario.path.string() + ": motion: " + e.what());
    }
  if (optimized && !o.quiet)
    std::fprintf(stderr, "contacto solve: motion.optimized: joint motion, forces and limits in one NLP (exchange rounds)\n");

  if (problem && problem->csv_fit && !o.quiet) {
    const MotionFit& f = *problem->csv_fit;
    std::fprintf(stderr,
                 "contacto solve: CSV fit: max joint error %.3g rad (%s), base %.3g m / %.3g rad, %d control points "
                 "(%d refinements; the requested knots gave %.3g rad, %.3g m)\n",
                 f.error.max_joint_rad, f.error.joint.c_str(), f.error.max_base_m, f.error.max_base_rad,
                 f.spline.numControlPoints(), f.refinements, f.initial_error.max_joint_rad, f.initial_error.max_base_m);
  }

  ProgressCallback progress;
  if (!o.quiet && !o.verbose) {
    std::fprintf(stderr, "%5s %16s %10s %10s   (objective as scaled by the force layer; inf_pr, inf_du: IPOPT)\n", "iter",
                 "objective", "inf_pr", "inf_du");
    progress = [round = 0](const IterationInfo& it) mutable {
      // The exchange strategy chains solves (one line per round by the active-set method): say when
      // a new one starts, with its rows.
      char extra[96] = "";
      if (it.round != round) {
        std::snprintf(extra, sizeof extra, "  [exchange round %d: %ld constraints]", it.round, it.constraints);
        round = it.round;
      }
      std::fprintf(stderr, "%5d %16.9e %10.3e %10.3e%s%s\n", it.iteration, it.objective, it.inf_pr, it.inf_du,
                   it.restoration ? "  (restoration)" : "", extra);
      return true;
    };
  }
  // motion.optimized: the trajectory optimization gives the motion and the forces together; the
  // force outputs and dense check below then run on its splines (io/trajectory_run.hpp).
  std::optional<io::TrajectoryRun> trajectory;
  if (optimized) {
    trajectory.emplace(io::solveOptimizedMotion(scenario, progress));
    problem = std::move(trajectory->problem);
  }
  const ForceOptimizationInput& input = problem->input;
  if (!o.quiet && !optimized)
    std::fprintf(stderr, "contacto solve: motion %.3f s (%.2f s to build), %ld contact points, f~ of dimension %ld, %s\n",
                 input.motion.t1() - input.motion.t0(), problem->motion_time_s,
                 static_cast<long>(input.contacts.pointCount()), static_cast<long>(input.contacts.reducedDimension()),
                 toString(input.settings.formulation).c_str());
  const ForceOptimizationResult result = [&] {
    if (optimized) return *trajectory->result;
    try {
      return optimizeForces(input, progress);
    } catch (const InputError& e) {
      // The force layer sees contact points and a motion, not the file: say which fields made them.
      throw InputError(scenario.path.string() + ": contacts (contacts.file, contacts.root, contacts.scale) and " +
                       "robot.base_pose: " + e.what());
    }
  }();

  io::SolveRun run;
  run.scenario = &scenario;
  run.overrides = overrides;
  run.problem = &*problem;
  run.result = &result;
  run.times = io::outputTimes(input.motion.t0(), input.motion.t1(), scenario.output.rate);
  {
    ForceEvaluator evaluator(input, result.force_spline);
    run.dense = denseCheck(evaluator, input, result, run.times);
  }
  // The per-instant check (docs/diagnosis.md): whether the motion itself is feasible, so that an
  // unsolved run says why. Its advice depends on the outcome.
  FrictionDiagnosis diagnosis = diagnoseFriction(input, run.times);
  diagnosis.advice = diagnosisAdvice(diagnosis, input, nlp::isSolved(result.solver.status));
  run.diagnosis = &diagnosis;
  // `certify: true`: the certificate of a solved run goes into report.json (docs/certificate.md).
  std::optional<certify::ContactCertificate> certificate;
  std::optional<certify::TrajectoryCertificate> trajectory_certificate;
  if (scenario.certify.enabled && nlp::isSolved(result.solver.status)) {
    if (!o.quiet) std::fprintf(stderr, "contacto solve: certifying the solution (interval Taylor models)\n");
    certificate = certify::certifyContactForces(input, result.force_spline, result.intervals,
                                                io::certifySettings(scenario.certify));
    run.certificate = io::certificateJson(*certificate);
    if (const auto limits = io::trajectoryLimits(scenario)) {  // motion.optimized: its own constraints too
      trajectory_certificate = certify::certifyTrajectory(input, result.force_spline, result.intervals, *limits,
                                                          io::certifySettings(scenario.certify).certify);
      io::addTrajectoryCertificate(*run.certificate, *trajectory_certificate);
    }
  }
  // --view: the page is made from the files just written, inside the same atomic directory write.
  // Like the figures, a page that cannot be made is a warning (in report.json), not a lost solve.
  std::string view_note;
  io::ExtraOutputs view_output;
  if (o.view)
    view_output = [&view_note](const std::filesystem::path& tmp, nlohmann::json& report) {
      try {
        const std::string html = viewer::viewerHtml(viewer::viewJson(viewer::loadViewData(tmp)));
        writeFileAtomically(tmp / "view.html", [&](std::ostream& out) { out << html; });
        report["view"] = {{"made", true}, {"file", "view.html"}, {"note", ""}};
      } catch (const std::exception& e) {
        view_note = e.what();
        report["view"] = {{"made", false}, {"file", ""}, {"note", view_note}};
      }
    };
  io::ExtraOutputs extra = view_output;
  const auto trajectory_figure_result = std::make_shared<io::FigureResult>();
  if (optimized) {
    const io::ExtraOutputs trajectory_output = io::trajectoryOutputs(*trajectory, run.times);
    const io::ExtraOutputs trajectory_figures = io::trajectoryFigureOutputs(
        *trajectory, run.times, plotScript().parent_path() / "plot_trajectory.py", scenario.output.figures,
        trajectory_figure_result);
    extra = [trajectory_output, trajectory_figures, view_output](const std::filesystem::path& tmp, nlohmann::json& report) {
      trajectory_output(tmp, report);  // first: the page then sees torques.csv and the full report
      trajectory_figures(tmp, report);  // com.csv, the torque limits, torque_ratio.png, com_drift.png
      if (view_output) view_output(tmp, report);
    };
  }
  const io::FigureResult figures = io::writeSolveOutputs(o.out, run, plotScript(), extra);

  int code = exitCodeFor(result.solver.status);
  if (certificate && certificate->verdict != certify::Verdict::Certified) code = kExitCheckFailed;
  if (trajectory_certificate && trajectory_certificate->verdict != certify::Verdict::Certified) code = kExitCheckFailed;
  const double weight = input.model->weight();
  std::printf("scenario      %s (%s)\n", scenario.name.c_str(), scenario.path.string().c_str());
  std::printf("status        %s (%s), exit code %d\n", std::string(nlp::toString(result.solver.status)).c_str(),
              result.solver.message.c_str(), code);
  std::printf("problem       %d variables, %d constraints, %zu intervals, K = %d, %s", result.variables,
              result.constraints, result.intervals.size(), input.settings.taylor_order,
              toString(input.settings.formulation).c_str());
  if (result.strategy == ContinuousStrategy::Exchange) {
    std::printf(" (exchange: %d rounds", result.exchange_rounds);
    if (std::isfinite(result.taylor_min_margin)) std::printf(", Taylor-model margin %.3g N", result.taylor_min_margin);
    std::printf(")");
  }
  std::printf("\n");
  if (problem->csv_fit) {
    const MotionFit& f = *problem->csv_fit;
    std::printf("motion fit    max joint error %.3g rad (%s, t = %.4f s), base %.3g m / %.3g rad, %d control points\n",
                f.error.max_joint_rad, f.error.joint.c_str(), f.error.t_joint + problem->csv_time_offset,
                f.error.max_base_m, f.error.max_base_rad, f.spline.numControlPoints());
  }
  std::printf("solver        %d iterations, objective %.9g, setup %.4f s, solve %.4f s\n", result.solver.iterations,
              result.solver.objective, result.setup_time_s, result.solve_time_s);
  std::printf("dense check   %d samples: max FED residual %.3g (%.3g of the weight), min f_n %.6g N,\n",
              run.dense.samples, run.dense.max_fed_residual, run.dense.max_fed_residual / weight,
              run.dense.min_normal_force);
  std::printf("              min cone margin %.6g N (t = %.4f s), max cone ratio %.6g: %s\n", run.dense.min_cone_margin,
              run.dense.t_min_cone_margin, run.dense.max_cone_ratio,
              io::denseCheckPasses(run.dense, weight) ? "passed" : "FAILED");
  if (!nlp::isSolved(result.solver.status)) printDiagnosis(diagnosis);
  if (certificate) std::printf("%s", io::formatCertificate(*certificate).c_str());
  if (trajectory_certificate) std::printf("%s", io::formatTrajectoryCertificate(*trajectory_certificate).c_str());
  if (optimized) {
    const auto t = trajectory->trajectoryLine();
    std::printf("trajectory    %s\n", t.c_str());
  }
  std::printf("outputs       %s/{report.json, trajectory.csv, forces.csv, surface_forces.csv, solution.json%s}\n",
              o.out.c_str(), optimized ? ", torques.csv, com.csv" : "");
  if (figures.made) {
    for (const auto& f : figures.files) std::printf("figure        %s/%s\n", o.out.c_str(), f.c_str());
    for (const auto& f : trajectory_figure_result->files) std::printf("figure        %s/%s\n", o.out.c_str(), f.c_str());
    if (optimized && scenario.output.figures && !trajectory_figure_result->made)
      std::fprintf(stderr, "contacto solve: warning: trajectory figures: %s\n", trajectory_figure_result->note.c_str());
  } else {
    std::printf("figures       not made: %s\n", figures.note.c_str());
    if (scenario.output.figures) std::fprintf(stderr, "contacto solve: warning: %s\n", figures.note.c_str());
  }
  if (o.view) {
    if (view_note.empty()) std::printf("view          %s/view.html\n", o.out.c_str());
    else std::fprintf(stderr, "contacto solve: warning: view.html not made: %s\n", view_note.c_str());
  }
  return code;
}

const CommandRegistrar registrar{Command{
    "solve", "Optimize the contact forces of a scenario (YAML) and write report, CSVs and figures",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<SolveOptions>();
      sub.add_option("scenario", o->scenario, "Scenario file (YAML, docs/scenarios.md)")->required();
      sub.add_option("--out,-o", o->out, "Output directory (replaced atomically when the run completes)")->required();
      auto* quiet = sub.add_flag("--quiet,-q", o->quiet, "No progress on stderr");
      sub.add_flag("--verbose,-v", o->verbose, "Show IPOPT's own output (print level 5)")->excludes(quiet);
      CLI::Option* formulation = sub.add_option("--formulation", o->formulation,
                     "Override constraints.formulation: continuous-min, continuous-critical, sampled, hull");
      CLI::Option* mu = sub.add_option("--mu", o->mu, "Override the friction coefficient of every contact (> 0)");
      sub.add_flag("--no-figures", o->no_figures, "Do not draw the figures");
      sub.add_flag("--view", o->view, "Also write view.html, the run in 3D in the browser (as `contacto view DIR`)");
      return [o, formulation, mu] {
        o->formulation_given = formulation->count() > 0;
        o->mu_given = mu->count() > 0;
        return runSolve(*o);
      };
    }}};

}  // namespace
}  // namespace contacto::cli
