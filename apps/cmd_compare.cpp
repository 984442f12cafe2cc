// `contacto compare SCENARIO.yaml --out DIR [--rate HZ] [--mu MU] [--formulations LIST]`: solves the
// scenario with every constraint formulation (continuous-min, continuous-critical, sampled with one
// and with four samples per interval, hull), checks each solution densely, prints the table and
// writes DIR/compare.{md,csv,json} (each atomically).
#include <cstdio>
#include <memory>
#include <string>

#include "command.hpp"
#include "output_folder_option.hpp"
#include "study_limits.hpp"
#include "contacto/core/error.hpp"
#include "contacto/io/input_limits.hpp"
#include "contacto/study/formulation_comparison.hpp"
#include "contacto/study/frontier.hpp"
#include "contacto/study/scenario_input.hpp"

namespace contacto::cli {
namespace {

struct CompareOptions {
  std::string scenario, out, formulations;
  double rate = 1000.0, mu = 0.0;
  bool mu_given = false;
  bool quiet = false;
  StudyLimitOptions limits;
};

int runCompare(const CompareOptions& o) {
  validateOutOption(o.out, {o.scenario});
  const std::vector<study::FormulationCase> cases = study::selectCases(o.formulations);
  if (!o.quiet) std::fprintf(stderr, "contacto compare: %s: building the problem\n", o.scenario.c_str());
  study::StudyProblem p = study::loadStudyProblem(o.scenario);
  if (o.mu_given) {
    if (!(o.mu >= io::kMinFriction && o.mu <= io::kMaxFriction))
      throw InputError("--mu: expected a friction coefficient in [1e-6, 1000], got " + std::to_string(o.mu));
    p.input = study::withFriction(p.input, o.mu);
  }
  study::Comparison cmp;
  cmp.scenario = p.name;
  cmp.mu = p.input.contacts.root().mu;
  cmp.contact_points = static_cast<int>(p.input.contacts.pointCount());
  cmp.strategy = toString(p.input.settings.strategy);
  cmp.constraint_margin = p.input.settings.constraint_margin;
  const study::SolveLimits limits = o.limits.limits();
  for (const study::FormulationCase& c : cases) {
    cmp.rows.push_back(study::runCase(p.input, c, o.rate, limits));
    if (!o.quiet) reportSolve("compare", p.name + " " + c.label, cmp.rows.back());
  }
  study::writeComparison(cmp, o.out, outputRules({o.scenario}));
  std::printf("%s", study::comparisonMarkdown(cmp).c_str());
  std::printf("\noutputs: %s/compare.{md,csv,json}\n", o.out.c_str());
  return kExitSolved;
}

const CommandRegistrar registrar{Command{
    "compare", "Solve a scenario with every constraint formulation and tabulate the dense checks",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<CompareOptions>();
      sub.add_option("scenario", o->scenario, "Scenario file (YAML)")->required();
      sub.add_option("--out,-o", o->out, "Output directory (compare.md, compare.csv, compare.json)")->required();
      sub.add_option("--rate", o->rate, "Dense check rate [Hz] (plus the intervals' critical points)");
      CLI::Option* mu = sub.add_option("--mu", o->mu, "Override the friction coefficient of every contact (> 0)");
      sub.add_option("--formulations", o->formulations,
                     "Comma-separated subset of continuous-min, continuous-critical, sampled-x1, sampled-x4, hull");
      sub.add_flag("--quiet,-q", o->quiet, "No progress on stderr");
      o->limits.add(sub, 0, 0.0);
      return [o, mu] {
        o->mu_given = mu->count() > 0;
        return runCompare(*o);
      };
    }}};

}  // namespace
}  // namespace contacto::cli
