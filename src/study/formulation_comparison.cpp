// Every formulation on one problem, densely checked; tables as Markdown, CSV and JSON.
#include "contacto/study/formulation_comparison.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/output_folder.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_expansion.hpp"
#include "table_numbers.hpp"

namespace contacto::study {

using detail::finiteOrNull;
using detail::num;

std::vector<FormulationCase> standardCases() {
  return {{"continuous-min", ConstraintFormulation::ContinuousMin, 1},
          {"continuous-critical", ConstraintFormulation::ContinuousCritical, 1},
          {"sampled-x1", ConstraintFormulation::Sampled, 1},
          {"sampled-x4", ConstraintFormulation::Sampled, 4},
          {"hull", ConstraintFormulation::Hull, 1}};
}

std::vector<double> denseTimes(double t0, double t1, double rate) {
  if (!(t1 > t0) || !std::isfinite(t0) || !std::isfinite(t1))
    throw InputError("dense check: expected a time range t0 < t1, got [" + std::to_string(t0) + ", " +
                     std::to_string(t1) + "]");
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw InputError("dense check: rate must be a positive number of Hz, got " + std::to_string(rate));
  const int n = std::max(2, static_cast<int>(std::ceil((t1 - t0) * rate)) + 1);
  std::vector<double> times(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) times[static_cast<std::size_t>(i)] = t0 + (t1 - t0) * i / (n - 1);
  return times;
}

bool CaseOutcome::solved() const { return nlp::isSolved(status); }

bool CaseOutcome::denselyFeasible() const {
  return solved() && dense.min_cone_margin >= -kFeasibilityTolerance &&
         dense.min_normal_force >= -kFeasibilityTolerance;
}

ForceOptimizationInput withFormulation(const ForceOptimizationInput& input, const FormulationCase& c) {
  ForceOptimizationInput out = input;
  out.settings.formulation = c.formulation;
  out.settings.samples_per_interval = c.samples_per_interval;
  return out;
}

ForceOptimizationInput withLimits(const ForceOptimizationInput& input, const SolveLimits& limits) {
  if (limits.max_iterations < 0 || !(limits.cpu_time_s >= 0.0) || !(limits.wall_time_s >= 0.0))
    throw InputError("solve limits: expected max_iterations >= 0 and time limits >= 0 s (0: keep), got " +
                     std::to_string(limits.max_iterations) + ", " + std::to_string(limits.cpu_time_s) + " s, " +
                     std::to_string(limits.wall_time_s) + " s");
  ForceOptimizationInput out = input;
  if (limits.max_iterations > 0) out.solver.max_iterations = limits.max_iterations;
  if (limits.cpu_time_s > 0.0) out.solver.max_cpu_time = limits.cpu_time_s;
  if (limits.mumps_mem_percent) out.solver.mumps_mem_percent = limits.mumps_mem_percent;
  for (const auto& [name, value] : limits.ipopt_options) out.solver.extra_options[name] = value;
  return out;
}

ForceOptimizationResult optimizeWithinWallTime(const ForceOptimizationInput& input, double wall_time_s) {
  // IPOPT 3.11 has no max_wall_time, so the per-iteration callback stops it.
  const auto start = std::chrono::steady_clock::now();
  bool wall_limit_hit = false;
  ProgressCallback progress;
  if (wall_time_s > 0.0)
    progress = [&](const IterationInfo&) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      wall_limit_hit = elapsed > wall_time_s;
      return !wall_limit_hit;
    };
  ForceOptimizationResult r = optimizeForces(input, progress);
  if (wall_limit_hit && r.solver.status == SolverStatus::UserStop) {
    r.solver.status = SolverStatus::TimeLimit;
    char buf[96];
    std::snprintf(buf, sizeof buf, "wall-clock limit of %g s reached (study limit)", wall_time_s);
    r.solver.message = buf;
  }
  return r;
}

CaseOutcome runCase(const ForceOptimizationInput& input, const FormulationCase& c, double rate) {
  return runCase(input, c, rate, SolveLimits{});
}

CaseOutcome runCase(const ForceOptimizationInput& input, const FormulationCase& c, double rate,
                    const SolveLimits& limits) {
  const ForceOptimizationInput in = withFormulation(withLimits(input, limits), c);
  const ForceOptimizationResult r = optimizeWithinWallTime(in, limits.wall_time_s);
  CaseOutcome o;
  o.formulation = c;
  o.status = r.solver.status;
  o.message = r.solver.message;
  o.iterations = r.solver.iterations;
  o.setup_time_s = r.setup_time_s;
  o.solve_time_s = r.solve_time_s;
  o.objective = r.solver.objective;
  o.variables = r.variables;
  o.constraints = r.constraints;
  o.intervals = static_cast<int>(r.intervals.size());
  o.exchange_rounds = r.exchange_rounds;
  ForceEvaluator evaluator(in, r.force_spline);
  o.dense = denseCheck(evaluator, in, r, denseTimes(in.motion.t0(), in.motion.t1(), rate));
  o.violation_between_samples =
      c.formulation == ConstraintFormulation::Sampled
          ? std::max(0.0, -std::min(o.dense.min_cone_margin, o.dense.min_normal_force))
          : std::numeric_limits<double>::quiet_NaN();
  return o;
}

Comparison compareFormulations(const ForceOptimizationInput& input, const std::string& scenario,
                               const std::vector<FormulationCase>& cases, double rate, const SolveLimits& limits) {
  Comparison cmp;
  cmp.scenario = scenario;
  cmp.mu = input.contacts.root().mu;
  cmp.contact_points = static_cast<int>(input.contacts.pointCount());
  cmp.strategy = toString(input.settings.strategy);
  cmp.constraint_margin = input.settings.constraint_margin;
  // One expansion of the motion for every formulation (and every dense check).
  ForceOptimizationInput shared = input;
  if (!cases.empty() && !(shared.expansion && shared.expansion->serves(shared)))
    shared.expansion = std::make_shared<const ForceExpansion>(input);
  for (const FormulationCase& c : cases) cmp.rows.push_back(runCase(shared, c, rate, limits));
  return cmp;
}

std::string comparisonMarkdown(const Comparison& cmp) {
  std::ostringstream s;
  s << "### " << cmp.scenario << " (mu = " << num(cmp.mu) << ", " << cmp.contact_points << " contact points, "
    << "continuous strategy " << cmp.strategy << ", constraint margin " << num(cmp.constraint_margin) << " N)\n\n"
    << "| formulation | status | iterations (IPOPT solves) | constraints | setup [s] | solve [s] | objective | "
       "dense min cone margin [N] | dense min normal force [N] | max cone ratio | violation between samples [N] "
       "| densely feasible |\n"
    << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const CaseOutcome& o : cmp.rows)
    s << "| " << o.formulation.label << " | " << nlp::toString(o.status) << " | " << o.iterations
      << (o.exchange_rounds > 1 ? " (" + std::to_string(o.exchange_rounds) + ")" : std::string()) << " | "
      << o.constraints << " | " << num(o.setup_time_s, "%.3f") << " | " << num(o.solve_time_s, "%.3f") << " | "
      << num(o.objective, "%.6g") << " | " << num(o.dense.min_cone_margin, "%.3e") << " | "
      << num(o.dense.min_normal_force, "%.3e") << " | " << num(o.dense.max_cone_ratio, "%.6f") << " | "
      << num(o.violation_between_samples, "%.3e") << " | " << (o.denselyFeasible() ? "yes" : "no") << " |\n";
  return s.str();
}

std::string comparisonCsv(const Comparison& cmp) {
  std::ostringstream s;
  s.precision(10);
  s << "scenario,mu,contact_points,formulation,samples_per_interval,status,iterations,variables,constraints,"
       "intervals,setup_time_s,solve_time_s,objective,min_cone_margin,t_min_cone_margin,min_normal_force,"
       "max_cone_ratio,max_fed_residual,dense_samples,violation_between_samples,densely_feasible\n";
  for (const CaseOutcome& o : cmp.rows)
    s << cmp.scenario << ',' << cmp.mu << ',' << cmp.contact_points << ',' << o.formulation.label << ','
      << o.formulation.samples_per_interval << ',' << nlp::toString(o.status) << ',' << o.iterations << ','
      << o.variables << ',' << o.constraints << ',' << o.intervals << ',' << o.setup_time_s << ','
      << o.solve_time_s << ',' << o.objective << ',' << o.dense.min_cone_margin << ','
      << o.dense.t_min_cone_margin << ',' << o.dense.min_normal_force << ',' << o.dense.max_cone_ratio << ','
      << o.dense.max_fed_residual << ',' << o.dense.samples << ','
      << (std::isnan(o.violation_between_samples) ? std::string() : num(o.violation_between_samples, "%.10g"))
      << ',' << (o.denselyFeasible() ? "true" : "false") << '\n';
  return s.str();
}

std::string comparisonJson(const Comparison& cmp) {
  nlohmann::json rows = nlohmann::json::array();
  for (const CaseOutcome& o : cmp.rows)
    rows.push_back({{"formulation", o.formulation.label},
                    {"samples_per_interval", o.formulation.samples_per_interval},
                    {"status", std::string(nlp::toString(o.status))},
                    {"message", o.message},
                    {"iterations", o.iterations},
                    {"exchange_rounds", o.exchange_rounds},
                    {"variables", o.variables},
                    {"constraints", o.constraints},
                    {"intervals", o.intervals},
                    {"setup_time_s", o.setup_time_s},
                    {"solve_time_s", o.solve_time_s},
                    {"objective", finiteOrNull(o.objective)},
                    {"dense",
                     {{"min_cone_margin", finiteOrNull(o.dense.min_cone_margin)},
                      {"t_min_cone_margin", o.dense.t_min_cone_margin},
                      {"min_normal_force", finiteOrNull(o.dense.min_normal_force)},
                      {"max_cone_ratio", finiteOrNull(o.dense.max_cone_ratio)},
                      {"max_fed_residual", finiteOrNull(o.dense.max_fed_residual)},
                      {"samples", o.dense.samples}}},
                    {"violation_between_samples", finiteOrNull(o.violation_between_samples)},
                    {"densely_feasible", o.denselyFeasible()}});
  const nlohmann::json j = {{"scenario", cmp.scenario},
                            {"mu", cmp.mu},
                            {"contact_points", cmp.contact_points},
                            {"strategy", cmp.strategy},
                            {"constraint_margin_N", cmp.constraint_margin},
                            {"feasibility_tolerance_N", kFeasibilityTolerance},
                            {"rows", rows}};
  return j.dump(2) + "\n";
}

void writeComparison(const Comparison& cmp, const std::filesystem::path& dir,
                     const OutputFolderRules& rules) {
  writeDirectoryAtomically(dir, rules, [&](const std::filesystem::path& tmp) {
    writeFileAtomically(tmp / "compare.md", [&](std::ostream& o) { o << comparisonMarkdown(cmp); });
    writeFileAtomically(tmp / "compare.csv", [&](std::ostream& o) { o << comparisonCsv(cmp); });
    writeFileAtomically(tmp / "compare.json", [&](std::ostream& o) { o << comparisonJson(cmp); });
  });
}

}  // namespace contacto::study

namespace contacto::study {

std::vector<FormulationCase> selectCases(const std::string& labels, const std::string& field) {
  const std::vector<FormulationCase> all = standardCases();
  if (labels.empty()) return all;
  std::vector<FormulationCase> out;
  std::size_t start = 0;
  while (start <= labels.size()) {
    const std::size_t end = std::min(labels.find(',', start), labels.size());
    const std::string label = labels.substr(start, end - start);
    bool found = false;
    for (const FormulationCase& c : all)
      if (c.label == label) {
        out.push_back(c);
        found = true;
      }
    if (!found) {
      std::string names;
      for (const FormulationCase& c : all) names += (names.empty() ? "" : ", ") + c.label;
      throw InputError(field + ": unknown formulation '" + label + "'; expected a comma-separated list of " + names);
    }
    start = end + 1;
  }
  return out;
}

}  // namespace contacto::study
