// `contacto scaling --out DIR --intervals-scenario S.yaml --points-scenarios A.yaml B.yaml ...
// [--spans 5] [--intervals 5,10,20,40,80] [--points-intervals 20] [--repeats 3]`: solve time of the
// force problem against the number of constraint intervals (motion refitted on `spans` uniform
// spans, force spline with as many spans, each span cut into N / spans intervals) and against the
// number of contact points (one scenario per contact set), per formulation, with least-squares
// slopes. Writes DIR/scaling.{md,csv,json}.
#include <cstdio>
#include <memory>
#include <sstream>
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

struct ScalingOptions {
  std::string out, intervals_scenario, formulations, intervals = "5,10,20,40,80";
  std::vector<std::string> points_scenarios;
  int spans = 5, points_intervals = 20, repeats = 1;
  bool quiet = false;
  StudyLimitOptions limits;
};

std::vector<int> parseCounts(const std::string& text) {
  std::vector<int> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    try {
      std::size_t used = 0;
      const int v = std::stoi(item, &used);
      if (used != item.size() || v < 1) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw InputError("--intervals: expected a comma-separated list of positive integers, got '" + text + "'");
    }
  }
  if (out.empty()) throw InputError("--intervals: expected at least one count");
  return out;
}

int runScaling(const ScalingOptions& o) {
  std::vector<std::string> inputs = o.points_scenarios;
  if (!o.intervals_scenario.empty()) inputs.push_back(o.intervals_scenario);
  validateOutOption(o.out, inputs);
  const std::vector<study::FormulationCase> cases = study::selectCases(o.formulations);
  const std::vector<int> counts = parseCounts(o.intervals);
  std::vector<study::ScalingPoint> points;
  const study::SolveLimits limits = o.limits.limits();
  auto measure = [&](const study::StudyProblem& p, int n) {
    const ForceOptimizationInput in = study::withUniformIntervals(p.input, o.spans, n);
    for (const study::FormulationCase& c : cases) {
      points.push_back(study::measureScaling(in, p.name, c, o.repeats, limits));
      if (!o.quiet)
        std::fprintf(stderr, "contacto scaling: %s, %d points, %d intervals, %s: %s, %d it, %.3f s\n",
                     p.name.c_str(), points.back().contact_points, points.back().intervals, c.label.c_str(),
                     std::string(nlp::toString(points.back().status)).c_str(), points.back().iterations,
                     points.back().solve_time_s);
    }
  };
  if (!o.intervals_scenario.empty()) {
    const study::StudyProblem p = study::loadStudyProblem(o.intervals_scenario);
    for (int n : counts) measure(p, n);
  }
  for (const std::string& file : o.points_scenarios) {
    const study::StudyProblem p = study::loadStudyProblem(file);
    if (file == o.intervals_scenario) {
      bool measured = false;
      for (int n : counts) measured = measured || n == o.points_intervals;
      if (measured) continue;
    }
    measure(p, o.points_intervals);
  }
  if (points.empty()) throw InputError("scaling: give --intervals-scenario and / or --points-scenarios");
  study::writeScaling(points, o.out, outputRules(inputs));
  std::printf("%s", study::scalingMarkdown(points).c_str());
  std::printf("\noutputs: %s/scaling.{md,csv,json}\n", o.out.c_str());
  return kExitSolved;
}

const CommandRegistrar registrar{Command{
    "scaling", "Solve time against the number of intervals and of contact points, per formulation",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ScalingOptions>();
      sub.add_option("--out,-o", o->out, "Output directory")->required();
      sub.add_option("--intervals-scenario", o->intervals_scenario, "Scenario whose interval count is varied");
      sub.add_option("--points-scenarios", o->points_scenarios, "Scenarios with different contact sets");
      sub.add_option("--spans", o->spans, "Uniform spans of the refitted motion and of the force spline");
      sub.add_option("--intervals", o->intervals, "Interval counts (multiples of --spans), comma-separated");
      sub.add_option("--points-intervals", o->points_intervals, "Interval count of the contact-point runs");
      sub.add_option("--repeats", o->repeats, "Solves per point (the fastest is kept)");
      sub.add_option("--formulations", o->formulations,
                     "Comma-separated subset of continuous-min, continuous-critical, sampled-x1, sampled-x4, hull");
      sub.add_flag("--quiet,-q", o->quiet, "No progress on stderr");
      o->limits.add(sub, 300, 30.0);
      return [o] { return runScaling(*o); };
    }}};

}  // namespace
}  // namespace contacto::cli
