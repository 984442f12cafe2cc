// Frontier and scaling tables.
#include "contacto/study/study_tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/output_folder.hpp"
#include "contacto/core/error.hpp"
#include "table_numbers.hpp"

namespace contacto::study {

using detail::finiteOrNull;
using detail::num;

namespace {

/// Per formulation label: fits of solve time (and of time per iteration) against intervals
/// (problem with the most distinct interval counts) and against contact points (at the most common
/// interval count): a straight line and a power law (log-log slope = growth exponent).
struct SeriesFit {
  LinearFit line;        ///< solve time [s] against the count
  LinearFit power;       ///< log solve time against log count
  LinearFit power_iter;  ///< log time per iteration against log count
  int points = 0;
};

struct ScalingFits {
  std::string intervals_problem;
  int points_intervals = 0;
  std::map<std::string, SeriesFit> vs_intervals, vs_points;
};

SeriesFit fitSeries(const std::vector<const ScalingPoint*>& pts, bool by_intervals) {
  std::vector<double> x, t, ti;
  for (const ScalingPoint* p : pts) {
    x.push_back(by_intervals ? p->intervals : p->contact_points);
    t.push_back(std::max(p->solve_time_s, 1e-6));
    ti.push_back(std::max(p->time_per_iteration_s, 1e-7));
  }
  SeriesFit f;
  f.line = fitLine(x, t);
  f.power = fitPowerLaw(x, t);
  f.power_iter = fitPowerLaw(x, ti);
  f.points = static_cast<int>(x.size());
  return f;
}

ScalingFits computeFits(const std::vector<ScalingPoint>& pts) {
  ScalingFits f;
  std::map<std::string, std::set<int>> counts;
  for (const ScalingPoint& p : pts) counts[p.problem].insert(p.intervals);
  std::size_t best = 0;
  for (const auto& [name, c] : counts)
    if (c.size() > best) {
      best = c.size();
      f.intervals_problem = name;
    }
  std::map<int, std::set<std::string>> problems_at;  // interval count -> problems measured there
  for (const ScalingPoint& p : pts) problems_at[p.intervals].insert(p.problem);
  std::size_t most = 0;
  for (const auto& [n, ps] : problems_at)
    if (ps.size() > most) {
      most = ps.size();
      f.points_intervals = n;
    }
  std::map<std::string, std::vector<const ScalingPoint*>> si, sp;
  for (const ScalingPoint& p : pts) {
    if (!nlp::isSolved(p.status)) continue;
    if (p.problem == f.intervals_problem) si[p.formulation.label].push_back(&p);
    if (p.intervals == f.points_intervals) sp[p.formulation.label].push_back(&p);
  }
  auto distinct = [](const std::vector<const ScalingPoint*>& v, bool by_intervals) {
    std::set<int> d;
    for (const ScalingPoint* p : v) d.insert(by_intervals ? p->intervals : p->contact_points);
    return d.size();
  };
  for (const auto& [label, v] : si)
    if (distinct(v, true) >= 2) f.vs_intervals[label] = fitSeries(v, true);
  for (const auto& [label, v] : sp)
    if (distinct(v, false) >= 2) f.vs_points[label] = fitSeries(v, false);
  return f;
}

}  // namespace

std::string frontierMarkdown(const std::vector<FrontierRow>& rows) {
  std::ostringstream s;
  const char* par = rows.empty() ? "value" : toString(rows.front().result.parameter);
  s << "| motion | formulation | smallest " << par << " solved | largest " << par
    << " failed | densely feasible there | dense min cone margin [N] | dense min normal force [N] | solves | time [s] |\n"
    << "|---|---|---:|---:|---|---:|---:|---:|---:|\n";
  for (const FrontierRow& r : rows) {
    const FrontierResult& f = r.result;
    // Not found: say how each try ended ("none (iteration_limit at 0.7, 0.36)").
    std::string none = "none";
    for (std::size_t i = 0; i < f.steps.size(); ++i)
      none += (i == 0 ? " (" : "; ") + std::string(nlp::toString(f.steps[i].status)) + " at " + num(f.steps[i].value);
    if (!f.steps.empty()) none += ")";
    const std::string value = f.found ? num(f.value) + (f.non_monotone ? " (not solved above: non-monotone)" : "") : none;
    s << "| " << r.problem << " | " << f.formulation.label << " | " << value
      << " | " << num(f.infeasible_below) << " | " << (f.found ? (f.at_value.denselyFeasible() ? "yes" : "**no**") : "-")
      << " | " << (f.found ? num(f.at_value.dense.min_cone_margin, "%.3e") : "-") << " | "
      << (f.found ? num(f.at_value.dense.min_normal_force, "%.3e") : "-") << " | " << f.solves << " | "
      << num(f.time_s, "%.1f") << " |\n";
  }
  return s.str();
}

std::string frontierCsv(const std::vector<FrontierRow>& rows) {
  std::ostringstream s;
  s.precision(10);
  s << "problem,formulation,parameter,found,value,infeasible_below,densely_feasible,min_cone_margin,min_normal_force,"
       "max_cone_ratio,status,iterations,solves,time_s,non_monotone\n";
  for (const FrontierRow& r : rows) {
    const FrontierResult& f = r.result;
    s << r.problem << ',' << f.formulation.label << ',' << toString(f.parameter) << ',' << (f.found ? "true" : "false")
      << ',' << f.value << ',' << (std::isnan(f.infeasible_below) ? std::string() : num(f.infeasible_below, "%.10g"))
      << ',' << (f.found && f.at_value.denselyFeasible() ? "true" : "false") << ','
      << f.at_value.dense.min_cone_margin << ',' << f.at_value.dense.min_normal_force << ','
      << f.at_value.dense.max_cone_ratio << ',' << nlp::toString(f.at_value.status) << ',' << f.at_value.iterations
      << ',' << f.solves << ',' << f.time_s << ',' << (f.non_monotone ? "true" : "false") << '\n';
  }
  return s.str();
}

std::string frontierJson(const std::vector<FrontierRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const FrontierRow& r : rows) {
    const FrontierResult& f = r.result;
    nlohmann::json steps = nlohmann::json::array();
    for (const FrontierStep& st : f.steps)
      steps.push_back({{"value", st.value},
                       {"status", std::string(nlp::toString(st.status))},
                       {"iterations", st.iterations},
                       {"time_s", st.time_s},
                       {"min_cone_margin", finiteOrNull(st.min_cone_margin)},
                       {"min_normal_force", finiteOrNull(st.min_normal_force)}});
    a.push_back({{"problem", r.problem},
                 {"formulation", f.formulation.label},
                 {"parameter", toString(f.parameter)},
                 {"found", f.found},
                 {"value", f.value},
                 {"non_monotone", f.non_monotone},
                 {"infeasible_below", finiteOrNull(f.infeasible_below)},
                 {"densely_feasible", f.found && f.at_value.denselyFeasible()},
                 {"min_cone_margin", finiteOrNull(f.at_value.dense.min_cone_margin)},
                 {"min_normal_force", finiteOrNull(f.at_value.dense.min_normal_force)},
                 {"max_cone_ratio", finiteOrNull(f.at_value.dense.max_cone_ratio)},
                 {"violation_between_samples", finiteOrNull(f.at_value.violation_between_samples)},
                 {"status", std::string(nlp::toString(f.at_value.status))},
                 {"steps", steps},
                 {"solves", f.solves},
                 {"time_s", f.time_s}});
  }
  return nlohmann::json{{"feasibility_tolerance_N", kFeasibilityTolerance}, {"rows", a}}.dump(2) + "\n";
}

std::string frontierStepsCsv(const std::vector<FrontierRow>& rows) {
  std::ostringstream s;
  s.precision(10);
  s << "problem,formulation,parameter,step,value,status,iterations,time_s,min_cone_margin,min_normal_force\n";
  for (const FrontierRow& r : rows)
    for (std::size_t i = 0; i < r.result.steps.size(); ++i) {
      const FrontierStep& st = r.result.steps[i];
      s << r.problem << ',' << r.result.formulation.label << ',' << toString(r.result.parameter) << ',' << i << ','
        << st.value << ',' << nlp::toString(st.status) << ',' << st.iterations << ',' << st.time_s << ','
        << st.min_cone_margin << ',' << st.min_normal_force << '\n';
    }
  return s.str();
}

void writeFrontier(const std::vector<FrontierRow>& rows, FrontierParameter parameter, const std::filesystem::path& dir,
                   const OutputFolderRules& rules) {
  const std::string stem = std::string("frontier_") + toString(parameter);
  writeDirectoryAtomically(dir, rules, [&](const std::filesystem::path& tmp) {
    writeFileAtomically(tmp / (stem + "_steps.csv"), [&](std::ostream& o) { o << frontierStepsCsv(rows); });
    writeFileAtomically(tmp / (stem + ".md"), [&](std::ostream& o) { o << frontierMarkdown(rows); });
    writeFileAtomically(tmp / (stem + ".csv"), [&](std::ostream& o) { o << frontierCsv(rows); });
    writeFileAtomically(tmp / (stem + ".json"), [&](std::ostream& o) { o << frontierJson(rows); });
  });
}

std::string scalingMarkdown(const std::vector<ScalingPoint>& pts) {
  std::ostringstream s;
  s << "| problem | contact points | intervals | formulation | status | iterations | variables | constraints | "
       "setup [s] | solve [s] | per iteration [ms] |\n"
    << "|---|---:|---:|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const ScalingPoint& p : pts)
    s << "| " << p.problem << " | " << p.contact_points << " | " << p.intervals << " | " << p.formulation.label
      << " | " << nlp::toString(p.status) << " | " << p.iterations << " | " << p.variables << " | " << p.constraints
      << " | " << num(p.setup_time_s, "%.3f") << " | " << num(p.solve_time_s, "%.3f") << " | "
      << num(1e3 * p.time_per_iteration_s, "%.2f") << " |\n";
  const ScalingFits f = computeFits(pts);
  auto table = [&](const std::map<std::string, SeriesFit>& fits, const char* unit) {
    s << "| formulation | exponent p (time ~ n^p) | R^2 (log-log) | exponent of time per iteration | "
         "linear slope [ms / "
      << unit << "] | R^2 (linear) | runs |\n|---|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& [label, fit] : fits)
      s << "| " << label << " | " << num(fit.power.slope, "%.2f") << " | " << num(fit.power.r2, "%.3f") << " | "
        << num(fit.power_iter.slope, "%.2f") << " | " << num(1e3 * fit.line.slope, "%.3f") << " | "
        << num(fit.line.r2, "%.3f") << " | " << fit.points << " |\n";
  };
  if (!f.vs_intervals.empty()) {
    s << "\nLeast-squares fits of solve time against the number of intervals (" << f.intervals_problem
      << ", solved runs only):\n\n";
    table(f.vs_intervals, "interval");
  }
  if (!f.vs_points.empty()) {
    s << "\nLeast-squares fits of solve time against the number of contact points (" << f.points_intervals
      << " intervals, solved runs only):\n\n";
    table(f.vs_points, "point");
  }
  return s.str();
}

std::string scalingCsv(const std::vector<ScalingPoint>& pts) {
  std::ostringstream s;
  s.precision(10);
  s << "problem,contact_points,intervals,formulation,status,iterations,variables,constraints,setup_time_s,"
       "solve_time_s,time_per_iteration_s\n";
  for (const ScalingPoint& p : pts)
    s << p.problem << ',' << p.contact_points << ',' << p.intervals << ',' << p.formulation.label << ','
      << nlp::toString(p.status) << ',' << p.iterations << ',' << p.variables << ',' << p.constraints << ','
      << p.setup_time_s << ',' << p.solve_time_s << ',' << p.time_per_iteration_s << '\n';
  return s.str();
}

std::string scalingJson(const std::vector<ScalingPoint>& pts) {
  nlohmann::json a = nlohmann::json::array();
  for (const ScalingPoint& p : pts)
    a.push_back({{"problem", p.problem},
                 {"contact_points", p.contact_points},
                 {"intervals", p.intervals},
                 {"formulation", p.formulation.label},
                 {"status", std::string(nlp::toString(p.status))},
                 {"iterations", p.iterations},
                 {"variables", p.variables},
                 {"constraints", p.constraints},
                 {"setup_time_s", p.setup_time_s},
                 {"solve_time_s", p.solve_time_s},
                 {"time_per_iteration_s", p.time_per_iteration_s}});
  const ScalingFits f = computeFits(pts);
  auto fitsJson = [](const std::map<std::string, SeriesFit>& fits) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [label, fit] : fits)
      j[label] = {{"exponent", fit.power.slope},
                  {"exponent_r2", fit.power.r2},
                  {"exponent_time_per_iteration", fit.power_iter.slope},
                  {"linear_slope_s", fit.line.slope},
                  {"linear_intercept_s", fit.line.intercept},
                  {"linear_r2", fit.line.r2},
                  {"runs", fit.points}};
    return j;
  };
  return nlohmann::json{{"points", a},
                        {"fit_vs_intervals", {{"problem", f.intervals_problem}, {"fits", fitsJson(f.vs_intervals)}}},
                        {"fit_vs_contact_points",
                         {{"intervals", f.points_intervals}, {"fits", fitsJson(f.vs_points)}}}}
             .dump(2) +
         "\n";
}

void writeScaling(const std::vector<ScalingPoint>& pts, const std::filesystem::path& dir,
                  const OutputFolderRules& rules) {
  writeDirectoryAtomically(dir, rules, [&](const std::filesystem::path& tmp) {
    writeFileAtomically(tmp / "scaling.md", [&](std::ostream& o) { o << scalingMarkdown(pts); });
    writeFileAtomically(tmp / "scaling.csv", [&](std::ostream& o) { o << scalingCsv(pts); });
    writeFileAtomically(tmp / "scaling.json", [&](std::ostream& o) { o << scalingJson(pts); });
  });
}

}  // namespace contacto::study
