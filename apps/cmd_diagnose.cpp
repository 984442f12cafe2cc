// `contacto diagnose SCENARIO.yaml [--out DIR] [--mu X] [--rate HZ] [--no-figures]`: only the
// per-instant friction check (docs/diagnosis.md): the smallest friction coefficient mu*(t) for which
// contact forces balancing the motion exist at each instant, against the scenario's mu. No force
// optimization. Exit codes (command.hpp): 0 every instant feasible at the scenario's mu, 3 the
// motion is infeasible (some instant needs more friction, or no forces exist there at all),
// 5 some instant's solver did not converge (its bounds are reported), 2 bad input.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "command.hpp"
#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"
#include "contacto/core/output_folder.hpp"
#include "contacto/forces/friction_diagnosis.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/figures.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "diagnosis_report.hpp"
#include "output_folder_option.hpp"

namespace contacto::cli {
namespace {

namespace fs = std::filesystem;

struct DiagnoseOptions {
  std::string scenario, out;
  double mu = 0.0, rate = 0.0;
  bool mu_given = false, rate_given = false;  // given on the command line (even as 0)
  bool no_figures = false, quiet = false;
};

fs::path plotScript() {
  if (const char* d = std::getenv("CONTACTO_SCRIPTS_DIR"); d && *d) return fs::path(d) / "plot_diagnosis.py";
  return (fs::path(CONTACTO_SOURCE_DATA_DIR) / ".." / "scripts" / "plot_diagnosis.py").lexically_normal();
}

int runDiagnose(const DiagnoseOptions& o) {
  if (!o.out.empty()) validateOutOption(o.out, {o.scenario});
  io::ScenarioOverrides overrides;
  if (o.mu_given) overrides.mu = o.mu;
  io::Scenario scenario = io::applyOverrides(io::loadScenario(o.scenario), overrides);
  if (o.rate_given) {
    if (!(o.rate > 0.0) || !(o.rate <= 1e5)) throw InputError("--rate: expected a rate in (0, 100000] Hz");
    scenario.output.rate = o.rate;
  }
  if (!o.quiet) std::fprintf(stderr, "contacto diagnose: %s: building the motion\n", scenario.name.c_str());
  std::optional<io::ScenarioProblem> problem;
  try {
    problem.emplace(io::buildScenarioProblem(scenario));
  } catch (const NumericError& e) {
    throw InputError(scenario.path.string() + ": motion: " + e.what());
  }
  const ForceOptimizationInput& input = problem->input;
  const std::vector<double> times = io::outputTimes(input.motion.t0(), input.motion.t1(), scenario.output.rate);
  const FrictionDiagnosis d = diagnoseFriction(input, times);

  std::printf("scenario      %s (%s)\n", scenario.name.c_str(), scenario.path.string().c_str());
  printDiagnosis(d);
  const int code = !d.per_instant_feasible ? kExitInfeasible : (d.not_converged_instants > 0 ? kExitSolverFailure : kExitSolved);
  std::printf("exit code     %d\n", code);
  if (o.out.empty()) return code;

  nlohmann::json report = io::diagnosisJson(d);
  report["scenario"] = scenario.path.string();
  report["scenario_name"] = scenario.name;
  report["output_rate_hz"] = scenario.output.rate;
  report["overrides"] = nlohmann::json::object();
  if (overrides.mu) report["overrides"]["mu"] = *overrides.mu;
  io::CsvTable table;
  table.columns = {"t", "mu_star", "mu_lower", "status", "refined"};
  table.values.resize(static_cast<Eigen::Index>(d.instants.size()), 5);
  for (std::size_t i = 0; i < d.instants.size(); ++i) {
    const InstantDiagnosis& x = d.instants[i];
    // Infinite mu* (no forces) is written as a large number the plot clips, with status 1.
    table.values.row(static_cast<Eigen::Index>(i)) << x.t, std::isfinite(x.mu) ? x.mu : 1e300, x.lower > 1e300 ? 1e300 : x.lower,
        x.status == InstantFrictionStatus::Bounded ? 0.0 : (x.status == InstantFrictionStatus::NoForces ? 1.0 : 2.0),
        x.refined ? 1.0 : 0.0;
  }
  io::FigureResult figures;
  writeDirectoryAtomically(o.out, outputRules({o.scenario}), [&](const fs::path& tmp) {
    writeFileAtomically(tmp / "diagnosis.csv", [&](std::ostream& out) { io::writeCsv(out, table); });
    fs::copy_file(scenario.path, tmp / "scenario.yaml");
    if (scenario.output.figures && !o.no_figures) {
      io::writeJson(tmp / "diagnosis.json", report);
      figures = io::makeFigures(plotScript(), tmp, {}, {"friction_needed.png"});
    } else {
      figures.note = "figures disabled";
    }
    report["figures"] = {{"made", figures.made}, {"files", figures.files}, {"note", figures.note}};
    io::writeJson(tmp / "diagnosis.json", report);
  });
  std::printf("outputs       %s/{diagnosis.json, diagnosis.csv, scenario.yaml}\n", o.out.c_str());
  if (figures.made) {
    for (const auto& f : figures.files) std::printf("figure        %s/%s\n", o.out.c_str(), f.c_str());
  } else {
    std::printf("figures       not made: %s\n", figures.note.c_str());
    if (scenario.output.figures && !o.no_figures) std::fprintf(stderr, "contacto diagnose: warning: %s\n", figures.note.c_str());
  }
  return code;
}

const CommandRegistrar registrar{Command{
    "diagnose", "Per-instant friction check of a scenario's motion: is the motion itself feasible? (no optimization)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<DiagnoseOptions>();
      sub.add_option("scenario", o->scenario, "Scenario file (YAML, docs/scenarios.md)")->required();
      sub.add_option("--out,-o", o->out, "Output directory (diagnosis.json, diagnosis.csv, friction_needed.png)");
      CLI::Option* mu = sub.add_option("--mu", o->mu, "Override the friction coefficient of every contact (> 0)");
      CLI::Option* rate = sub.add_option("--rate", o->rate, "Sampling rate [Hz] (default: the scenario's output.rate)");
      sub.add_flag("--no-figures", o->no_figures, "Do not draw the figure");
      sub.add_flag("--quiet,-q", o->quiet, "No progress on stderr");
      return [o, mu, rate] {
        o->mu_given = mu->count() > 0;
        o->rate_given = rate->count() > 0;
        return runDiagnose(*o);
      };
    }}};

}  // namespace
}  // namespace contacto::cli
