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
#include <utility>
#include <string>

#include "command.hpp"
#include "install_paths.hpp"
#include "output_folder_option.hpp"
#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"
#include "contacto/io/certify_outputs.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/solve_scenario.hpp"
#include "diagnosis_report.hpp"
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

/// plot_forces.py and plot_trajectory.py.
fs::path scriptsDir() {
  if (const char* d = std::getenv("CONTACTO_SCRIPTS_DIR"); d && *d) return fs::path(d);
  return shippedScriptsDir();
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
  if (optimized && !o.quiet)
    std::fprintf(stderr, "contacto solve: motion.optimized: joint motion, forces and limits in one NLP (exchange rounds)\n");

  io::SolveScenarioOptions options;
  if (!o.quiet) options.stage = [](io::SolveStage stage, const io::ScenarioSolve& s) {
      if (stage == io::SolveStage::Certifying) {
        std::fprintf(stderr, "contacto solve: certifying the solution (interval Taylor models)\n");
        return;
      }
      const io::ScenarioProblem& problem = *s.problem;
      if (problem.csv_fit) {
        const MotionFit& f = *problem.csv_fit;
        std::fprintf(stderr,
                     "contacto solve: CSV fit: max joint error %.3g rad (%s), base %.3g m / %.3g rad, %d control points "
                     "(%d refinements; the requested knots gave %.3g rad, %.3g m)\n",
                     f.error.max_joint_rad, f.error.joint.c_str(), f.error.max_base_m, f.error.max_base_rad,
                     f.spline.numControlPoints(), f.refinements, f.initial_error.max_joint_rad, f.initial_error.max_base_m);
      }
      const ForceOptimizationInput& input = problem.input;
      std::fprintf(stderr, "contacto solve: motion %.3f s (%.2f s to build), %ld contact points, f~ of dimension %ld, %s\n",
                   input.motion.t1() - input.motion.t0(), problem.motion_time_s,
                   static_cast<long>(input.contacts.pointCount()), static_cast<long>(input.contacts.reducedDimension()),
                   toString(input.settings.formulation).c_str());
    };
  if (!o.quiet && !o.verbose) {
    options.progress = [round = 0, header = true](const IterationInfo& it) mutable {
      if (header)  // before the first iteration: after what the motion stage printed
        std::fprintf(stderr, "%5s %16s %10s %10s   (objective as scaled by the force layer; inf_pr, inf_du: IPOPT)\n",
                     "iter", "objective", "inf_pr", "inf_du");
      header = false;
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
  // The solve sequence (motion, forces, dense check, diagnosis, certificate, tables, report) is the
  // library's, shared with the Python bindings (io/solve_scenario.hpp).
  const std::unique_ptr<io::ScenarioSolve> solve = io::solveScenario(std::move(scenario), overrides, options);
  const io::Scenario& sc = solve->scenario;
  const io::ScenarioProblem& problem = *solve->problem;
  const ForceOptimizationInput& input = problem.input;
  const ForceOptimizationResult& result = *solve->result;
  const io::SolveRun& run = solve->run;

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
  const io::ScenarioOutputsWritten written = io::writeScenarioOutputs(o.out, *solve, scriptsDir(), std::nullopt, view_output);
  const io::FigureResult& figures = written.figures;

  int code = exitCodeFor(result.solver.status);
  if (solve->certificate && solve->certificate->verdict != certify::Verdict::Certified) code = kExitCheckFailed;
  if (solve->trajectory_certificate && solve->trajectory_certificate->verdict != certify::Verdict::Certified)
    code = kExitCheckFailed;
  const double weight = input.model->weight();
  std::printf("scenario      %s (%s)\n", sc.name.c_str(), sc.path.string().c_str());
  std::printf("status        %s (%s), exit code %d\n", std::string(nlp::toString(result.solver.status)).c_str(),
              result.solver.message.c_str(), code);
  std::printf("problem       %d variables, %d constraints, %zu intervals, K = %d, %s", result.variables,
              result.constraints, result.intervals.size(), input.settings.taylor_order,
              toString(input.settings.formulation).c_str());
  if (result.strategy == ContinuousStrategy::Exchange) {
    std::printf(" (exchange: %d rounds", result.exchange_rounds);
    if (std::isfinite(result.taylor_min_margin)) std::printf(", Taylor-model margin %.3g N", result.taylor_min_margin);
    std::printf(")");
  } else if (result.solve_path != ForceSolvePath::Ipopt) {
    std::printf(" (%s", toString(result.solve_path).c_str());
    if (result.solve_path == ForceSolvePath::FixedRowQp && result.exchange_rounds > 1)
      std::printf(": %d QP rounds with tangent planes", result.exchange_rounds);
    if (result.solve_path == ForceSolvePath::FixedRowQpThenIpopt)
      std::printf(": %d active-set changes, then IPOPT", result.fixed_row_qp_changes);
    std::printf(")");
  }
  std::printf("\n");
  if (problem.csv_fit) {
    const MotionFit& f = *problem.csv_fit;
    std::printf("motion fit    max joint error %.3g rad (%s, t = %.4f s), base %.3g m / %.3g rad, %d control points\n",
                f.error.max_joint_rad, f.error.joint.c_str(), f.error.t_joint + problem.csv_time_offset,
                f.error.max_base_m, f.error.max_base_rad, f.spline.numControlPoints());
  }
  std::printf("solver        %d iterations, objective %.9g, setup %.4f s, solve %.4f s\n", result.solver.iterations,
              result.solver.objective, result.setup_time_s, result.solve_time_s);
  std::printf("dense check   %d samples: max FED residual %.3g (%.3g of the weight), min f_n %.6g N,\n",
              run.dense.samples, run.dense.max_fed_residual, run.dense.max_fed_residual / weight,
              run.dense.min_normal_force);
  std::printf("              min cone margin %.6g N (t = %.4f s), max cone ratio %.6g: %s\n", run.dense.min_cone_margin,
              run.dense.t_min_cone_margin, run.dense.max_cone_ratio, solve->denseCheckPassed() ? "passed" : "FAILED");
  if (!solve->solved()) printDiagnosis(*solve->diagnosis);
  if (solve->certificate) std::printf("%s", io::formatCertificate(*solve->certificate).c_str());
  if (solve->trajectory_certificate) std::printf("%s", io::formatTrajectoryCertificate(*solve->trajectory_certificate).c_str());
  if (optimized) {
    const auto t = solve->trajectory->trajectoryLine();
    std::printf("trajectory    %s\n", t.c_str());
  }
  std::printf("outputs       %s/{report.json, trajectory.csv, forces.csv, surface_forces.csv, solution.json%s}\n",
              o.out.c_str(), optimized ? ", torques.csv, com.csv" : "");
  if (figures.made) {
    for (const auto& f : figures.files) std::printf("figure        %s/%s\n", o.out.c_str(), f.c_str());
    for (const auto& f : written.trajectory_figures.files) std::printf("figure        %s/%s\n", o.out.c_str(), f.c_str());
    if (optimized && sc.output.figures && !written.trajectory_figures.made)
      std::fprintf(stderr, "contacto solve: warning: trajectory figures: %s\n", written.trajectory_figures.note.c_str());
  } else {
    std::printf("figures       not made: %s\n", figures.note.c_str());
    if (sc.output.figures) std::fprintf(stderr, "contacto solve: warning: %s\n", figures.note.c_str());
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
