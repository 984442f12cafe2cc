// Frontier and scaling tables.
#include "contacto/study/study_tables.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"

namespace contacto::study {

namespace {

std::string num(double v, const char* fmt = "%.4g") {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void ensureDir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--out " + dir.string() + ": cannot create the directory (" + ec.message() + ")");
}

/// Per formulation label: fits of solve time against intervals (problem with the most distinct
/// interval counts, at its most common contact count) and against contact points (at the most
/// common interval count).
struct ScalingFits {
  std::string intervals_problem;
  std::map<std::string, LinearFit> vs_intervals, vs_points;
  std::map<std::string, int> n_intervals, n_points;
};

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
  std::map<int, int> interval_frequency;
  for (const ScalingPoint& p : pts) ++interval_frequency[p.intervals];
  int common_intervals = 0, freq = 0;
  for (const auto& [n, k] : interval_frequency)
    if (k > freq) {
      freq = k;
      common_intervals = n;
    }
  std::map<std::string, std::vector<double>> xi, yi, xp, yp;
  for (const ScalingPoint& p : pts) {
    if (!nlp::isSolved(p.status)) continue;
    if (p.problem == f.intervals_problem) {
      xi[p.formulation.label].push_back(p.intervals);
      yi[p.formulation.label].push_back(p.solve_time_s);
    }
    if (p.intervals == common_intervals) {
      xp[p.formulation.label].push_back(p.contact_points);
      yp[p.formulation.label].push_back(p.solve_time_s);
    }
  }
  for (const auto& [label, x] : xi)
    if (std::set<double>(x.begin(), x.end()).size() >= 2) {
      f.vs_intervals[label] = fitLine(x, yi[label]);
      f.n_intervals[label] = static_cast<int>(x.size());
    }
  for (const auto& [label, x] : xp)
    if (std::set<double>(x.begin(), x.end()).size() >= 2) {
      f.vs_points[label] = fitLine(x, yp[label]);
      f.n_points[label] = static_cast<int>(x.size());
    }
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
    s << "| " << r.problem << " | " << f.formulation.label << " | " << (f.found ? num(f.value) : "none")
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
       "max_cone_ratio,status,iterations,solves,time_s\n";
  for (const FrontierRow& r : rows) {
    const FrontierResult& f = r.result;
    s << r.problem << ',' << f.formulation.label << ',' << toString(f.parameter) << ',' << (f.found ? "true" : "false")
      << ',' << f.value << ',' << (std::isnan(f.infeasible_below) ? std::string() : num(f.infeasible_below, "%.10g"))
      << ',' << (f.found && f.at_value.denselyFeasible() ? "true" : "false") << ','
      << f.at_value.dense.min_cone_margin << ',' << f.at_value.dense.min_normal_force << ','
      << f.at_value.dense.max_cone_ratio << ',' << nlp::toString(f.at_value.status) << ',' << f.at_value.iterations
      << ',' << f.solves << ',' << f.time_s << '\n';
  }
  return s.str();
}

std::string frontierJson(const std::vector<FrontierRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const FrontierRow& r : rows) {
    const FrontierResult& f = r.result;
    a.push_back({{"problem", r.problem},
                 {"formulation", f.formulation.label},
                 {"parameter", toString(f.parameter)},
                 {"found", f.found},
                 {"value", f.value},
                 {"infeasible_below", finiteOrNull(f.infeasible_below)},
                 {"densely_feasible", f.found && f.at_value.denselyFeasible()},
                 {"min_cone_margin", finiteOrNull(f.at_value.dense.min_cone_margin)},
                 {"min_normal_force", finiteOrNull(f.at_value.dense.min_normal_force)},
                 {"max_cone_ratio", finiteOrNull(f.at_value.dense.max_cone_ratio)},
                 {"violation_between_samples", finiteOrNull(f.at_value.violation_between_samples)},
                 {"status", std::string(nlp::toString(f.at_value.status))},
                 {"solves", f.solves},
                 {"time_s", f.time_s}});
  }
  return nlohmann::json{{"feasibility_tolerance_N", kFeasibilityTolerance}, {"rows", a}}.dump(2) + "\n";
}

void writeFrontier(const std::vector<FrontierRow>& rows, FrontierParameter parameter, const std::filesystem::path& dir) {
  ensureDir(dir);
  const std::string stem = std::string("frontier_") + toString(parameter);
  writeFileAtomically(dir / (stem + ".md"), [&](std::ostream& o) { o << frontierMarkdown(rows); });
  writeFileAtomically(dir / (stem + ".csv"), [&](std::ostream& o) { o << frontierCsv(rows); });
  writeFileAtomically(dir / (stem + ".json"), [&](std::ostream& o) { o << frontierJson(rows); });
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
  if (!f.vs_intervals.empty()) {
    s << "\nLeast-squares fit of solve time against the number of intervals (" << f.intervals_problem
      << ", solved runs):\n\n| formulation | slope [ms / interval] | intercept [s] | R^2 | points |\n|---|---:|---:|---:|---:|\n";
    for (const auto& [label, fit] : f.vs_intervals)
      s << "| " << label << " | " << num(1e3 * fit.slope, "%.3f") << " | " << num(fit.intercept, "%.4f") << " | "
        << num(fit.r2, "%.4f") << " | " << f.n_intervals.at(label) << " |\n";
  }
  if (!f.vs_points.empty()) {
    s << "\nLeast-squares fit of solve time against the number of contact points (solved runs):\n\n"
         "| formulation | slope [ms / point] | intercept [s] | R^2 | points |\n|---|---:|---:|---:|---:|\n";
    for (const auto& [label, fit] : f.vs_points)
      s << "| " << label << " | " << num(1e3 * fit.slope, "%.3f") << " | " << num(fit.intercept, "%.4f") << " | "
        << num(fit.r2, "%.4f") << " | " << f.n_points.at(label) << " |\n";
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
  nlohmann::json fi = nlohmann::json::object(), fp = nlohmann::json::object();
  for (const auto& [label, fit] : f.vs_intervals)
    fi[label] = {{"slope_s_per_interval", fit.slope}, {"intercept_s", fit.intercept}, {"r2", fit.r2}};
  for (const auto& [label, fit] : f.vs_points)
    fp[label] = {{"slope_s_per_point", fit.slope}, {"intercept_s", fit.intercept}, {"r2", fit.r2}};
  return nlohmann::json{{"points", a},
                        {"fit_vs_intervals", {{"problem", f.intervals_problem}, {"fits", fi}}},
                        {"fit_vs_contact_points", fp}}
             .dump(2) +
         "\n";
}

void writeScaling(const std::vector<ScalingPoint>& pts, const std::filesystem::path& dir) {
  ensureDir(dir);
  writeFileAtomically(dir / "scaling.md", [&](std::ostream& o) { o << scalingMarkdown(pts); });
  writeFileAtomically(dir / "scaling.csv", [&](std::ostream& o) { o << scalingCsv(pts); });
  writeFileAtomically(dir / "scaling.json", [&](std::ostream& o) { o << scalingJson(pts); });
}

}  // namespace contacto::study
