// `contacto frontier SCENARIO.yaml... --out DIR [--parameter mu|scale] [--lower L --upper U
// --tolerance T] [--formulations LIST]`: per scenario and formulation, the smallest friction
// coefficient (or surface scale) at which IPOPT finds forces, by bisection, and whether the forces
// found there are truly feasible when checked densely. Writes DIR/frontier_<parameter>.{md,csv,json}.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "output_folder_option.hpp"
#include "study_limits.hpp"
#include "contacto/core/error.hpp"
#include "contacto/study/scenario_input.hpp"
#include "contacto/study/study_tables.hpp"

namespace contacto::cli {
namespace {

struct FrontierOptions {
  std::vector<std::string> scenarios;
  std::string out, formulations, parameter = "mu";
  double lower = 0.02, upper = 1.5, tolerance = 0.005, rate = 1000.0;
  double relative_tolerance = 0.0;
  int retries = 2;
  bool quiet = false;
  StudyLimitOptions limits;
};

int runFrontier(const FrontierOptions& o) {
  validateOutOption(o.out, o.scenarios);
  study::FrontierSettings frontier;
  if (o.parameter == "mu")
    frontier.parameter = study::FrontierParameter::FrictionCoefficient;
  else if (o.parameter == "scale")
    frontier.parameter = study::FrontierParameter::SurfaceScale;
  else
    throw InputError("--parameter: expected mu or scale, got '" + o.parameter + "'");
  frontier.lower = o.lower;
  frontier.upper = o.upper;
  frontier.tolerance = o.tolerance;
  frontier.rate = o.rate;
  frontier.limits = o.limits.limits();
  frontier.retries_below_upper = o.retries;
  frontier.relative_tolerance = o.relative_tolerance;
  const std::vector<study::FormulationCase> cases = study::selectCases(o.formulations);
  std::vector<study::FrontierRow> rows;
  for (const std::string& file : o.scenarios) {
    if (!o.quiet) std::fprintf(stderr, "contacto frontier: %s: building the problem\n", file.c_str());
    const study::StudyProblem p = study::loadStudyProblem(file);
    for (const study::FormulationCase& c : cases) {
      study::FrontierObserver observer;
      if (!o.quiet)
        observer = [&](double v, const study::CaseOutcome& outcome) {
          char what[64];
          std::snprintf(what, sizeof what, " %s = %.4g", o.parameter.c_str(), v);
          reportSolve("frontier", p.name + " " + c.label + what, outcome);
        };
      study::FrontierRow row{p.name, study::findFrontier(p.input, c, frontier, observer)};
      if (!o.quiet)
        std::fprintf(stderr, "contacto frontier: %s %s: %s = %.4g (%d solves, %.1f s)\n", p.name.c_str(),
                     c.label.c_str(), o.parameter.c_str(), row.result.value, row.result.solves, row.result.time_s);
      rows.push_back(std::move(row));
    }
  }
  study::writeFrontier(rows, frontier.parameter, o.out, outputRules(o.scenarios));
  std::printf("%s", study::frontierMarkdown(rows).c_str());
  std::printf("\noutputs: %s/frontier_%s.{md,csv,json}\n", o.out.c_str(), o.parameter.c_str());
  return kExitSolved;
}

const CommandRegistrar registrar{Command{
    "frontier", "Smallest friction coefficient (or sole scale) each formulation solves, checked densely",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<FrontierOptions>();
      sub.add_option("scenarios", o->scenarios, "Scenario files (YAML)")->required();
      sub.add_option("--out,-o", o->out, "Output directory")->required();
      sub.add_option("--parameter", o->parameter, "mu (friction coefficient) or scale (soles about their centres)");
      sub.add_option("--lower", o->lower, "Lower end of the bisection bracket");
      sub.add_option("--upper", o->upper, "Upper end of the bisection bracket");
      sub.add_option("--tolerance", o->tolerance, "Stop when the bracket is this narrow");
      sub.add_option("--relative-tolerance", o->relative_tolerance,
                     "> 0: bisect geometrically and also stop when upper / lower - 1 is below this");
      sub.add_option("--rate", o->rate, "Dense check rate [Hz]");
      sub.add_option("--retries", o->retries,
                     "If the upper end is not solved, try this many values halfway down before giving up")
          ->capture_default_str();
      sub.add_option("--formulations", o->formulations,
                     "Comma-separated subset of continuous-min, continuous-critical, sampled-x1, sampled-x4, hull");
      sub.add_flag("--quiet,-q", o->quiet, "No progress on stderr");
      o->limits.add(sub, 300, 30.0);
      return [o] { return runFrontier(*o); };
    }}};

}  // namespace
}  // namespace contacto::cli
