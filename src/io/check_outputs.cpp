#include "contacto/io/check_outputs.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "contacto/contact/friction.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"

namespace contacto::io {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// report.json numbers: null stands for a non-finite value (JSON has none), +inf for ratios.
double reportNumber(const nlohmann::json& obj, const std::string& key, const std::string& file, const std::string& path) {
  const nlohmann::json& v = requireField(obj, key, file, path);
  if (v.is_null()) return kInf;
  if (!v.is_number()) throw InputError(file + ": " + path + "." + key + ": expected a number");
  return v.get<double>();
}

Eigen::Isometry3d poseFromJson(const nlohmann::json& j, const std::string& file) {
  try {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const auto& R = j.at("rotation");
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = R.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(c)).get<double>();
    for (int i = 0; i < 3; ++i) T.translation()(i) = j.at("translation").at(static_cast<std::size_t>(i)).get<double>();
    return T;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": root_pose: " + e.what());
  }
}

}  // namespace

OutputCheck checkOutputDirectory(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": not a directory (expected a `contacto solve` output)");
  const fs::path report_path = dir / "report.json", solution_path = dir / "solution.json";
  const fs::path forces_path = dir / "forces.csv", trajectory_path = dir / "trajectory.csv";
  const nlohmann::json report = readJson(report_path);
  const nlohmann::json solution = readJson(solution_path);
  const std::string rp = report_path.string(), sp = solution_path.string();
  if (requireField(solution, "format", sp) != "contacto-solution-1")
    throw InputError(sp + ": format: expected contacto-solution-1");
  const CsvTable forces = readCsv(forces_path);
  const CsvTable trajectory = readCsv(trajectory_path);

  // Rebuild the problem: the embedded scenario (paths resolved against its original folder), the
  // overrides of the run, the stored motion spline and root pose.
  Scenario scenario;
  ScenarioOverrides overrides;
  try {
    scenario = parseScenario(solution.at("scenario_yaml").get<std::string>(), solution.at("scenario_file").get<std::string>(),
                             solution.at("scenario_dir").get<std::string>());
    const auto& ov = solution.at("overrides");
    if (ov.contains("formulation")) overrides.formulation = ov.at("formulation").get<std::string>();
    if (ov.contains("mu")) overrides.mu = ov.at("mu").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(sp + ": " + e.what());
  }
  scenario = applyOverrides(scenario, overrides);
  ScenarioSetup setup = buildScenarioSetup(scenario);
  const std::string root_link = requireField(solution, "root_link", sp).get<std::string>();
  const Eigen::Isometry3d root_pose = poseFromJson(requireField(solution, "root_pose", sp), sp);
  BSpline motion = splineFromJson(requireField(solution, "motion_spline", sp), sp + ": motion_spline");
  const BSpline force_spline = splineFromJson(requireField(solution, "force_spline", sp), sp + ": force_spline");
  const ForceOptimizationInput input = assembleInput(scenario, std::move(setup), std::move(motion), root_link, root_pose);
  if (force_spline.dimension() != input.contacts.reducedDimension())
    throw InputError(sp + ": force_spline: dimension " + std::to_string(force_spline.dimension()) + ", expected 3k - 6 = " +
                     std::to_string(input.contacts.reducedDimension()));
  std::vector<std::pair<double, double>> intervals;
  try {
    for (const auto& iv : solution.at("intervals")) intervals.emplace_back(iv.at(0).get<double>(), iv.at(1).get<double>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(sp + ": intervals: " + e.what());
  }
  const Model& model = *input.model;
  const double weight = model.weight();
  ForceEvaluator evaluator(input, force_spline);

  OutputCheck out;
  out.status = requireField(report, "status", rp).get<std::string>();
  auto add = [&](CheckRow row, bool agreement) {
    if (!row.ok) {
      (agreement ? out.agrees : out.valid) = false;
      out.problems.push_back(row.quantity + ": " + row.verdict);
    }
    out.rows.push_back(std::move(row));
  };

  // --- The CSV files against the exact functions. ---
  ForceSample s;
  evaluator.evaluate(evaluator.t0(), s);
  std::vector<std::pair<std::string, int>> points;
  for (const PointSample& p : s.points) points.emplace_back(p.contact, p.index);
  if (forces.columns != forceColumns(points))
    throw InputError(forces_path.string() + ": the columns do not match the contact points of the scenario (expected t, " +
                     forceColumns(points)[1] + ", ...; " + std::to_string(forceColumns(points).size()) + " columns)");
  if (trajectory.columns != trajectoryColumns(model))
    throw InputError(trajectory_path.string() + ": the columns do not match the robot's joints");
  const std::vector<double> times = outputTimes(evaluator.t0(), evaluator.t1(), scenario.output.rate);
  if (forces.values.rows() != static_cast<Eigen::Index>(times.size()) || trajectory.values.rows() != forces.values.rows())
    throw InputError(dir.string() + ": forces.csv / trajectory.csv have " + std::to_string(forces.values.rows()) + " / " +
                     std::to_string(trajectory.values.rows()) + " rows, expected " + std::to_string(times.size()) +
                     " (output rate " + std::to_string(scenario.output.rate) + " Hz)");
  out.csv_samples = static_cast<int>(times.size());

  std::map<std::string, double> mu_reported;
  for (const auto& c : requireField(report, "contacts", rp))
    mu_reported[c.at("name").get<std::string>()] = c.at("mu").get<double>();
  double mu_diff = 0.0;
  for (const auto& [name, i] : points) {
    if (!mu_reported.count(name)) throw InputError(rp + ": contacts: no entry for contact '" + name + "'");
    mu_diff = std::max(mu_diff, std::abs(mu_reported[name] - input.contacts.surface(input.contacts.find(name)).mu));
  }

  double time_diff = 0, force_diff = 0, position_diff = 0, normal_diff = 0, joint_diff = 0, base_diff = 0;
  double csv_fed = 0, csv_min_fn = kInf, csv_min_margin = kInf, csv_max_ratio = 0;
  for (Eigen::Index r = 0; r < forces.values.rows(); ++r) {
    const double t = times[static_cast<std::size_t>(r)];
    time_diff = std::max({time_diff, std::abs(forces.values(r, 0) - t), std::abs(trajectory.values(r, 0) - t)});
    evaluator.evaluate(t, s);
    Eigen::Matrix<double, 6, 1> wrench = -s.wrench_df;  // FED residual from the file's p and f
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      const auto o = static_cast<Eigen::Index>(1 + 9 * k);
      const Eigen::Vector3d p = forces.values.row(r).segment<3>(o).transpose();
      const Eigen::Vector3d f = forces.values.row(r).segment<3>(o + 3).transpose();
      const Eigen::Vector3d n = forces.values.row(r).segment<3>(o + 6).transpose();
      position_diff = std::max(position_diff, (p - s.points[k].position).cwiseAbs().maxCoeff());
      force_diff = std::max(force_diff, (f - s.points[k].force).cwiseAbs().maxCoeff());
      normal_diff = std::max(normal_diff, (n - s.points[k].normal_inward).cwiseAbs().maxCoeff());
      wrench.head<3>() += f;
      wrench.tail<3>() += p.cross(f);
      const double mu = mu_reported[s.points[k].contact];
      csv_min_fn = std::min(csv_min_fn, normalFunction(n, f));
      csv_min_margin = std::min(csv_min_margin, coneMargin(mu, n, f));
      csv_max_ratio = std::max(csv_max_ratio, coneRatio(mu, n, f));
    }
    csv_fed = std::max(csv_fed, wrench.cwiseAbs().maxCoeff());
    // trajectory.csv
    const Eigen::Vector3d base = trajectory.values.row(r).segment<3>(1).transpose();
    const Eigen::Quaterniond qf(trajectory.values(r, 4), trajectory.values(r, 5), trajectory.values(r, 6), trajectory.values(r, 7));
    Eigen::Quaterniond qe(s.urdf_root_pose.linear());
    qe.normalize();
    const double qdiff = std::min((qf.coeffs() - qe.coeffs()).cwiseAbs().maxCoeff(), (qf.coeffs() + qe.coeffs()).cwiseAbs().maxCoeff());
    base_diff = std::max({base_diff, (base - s.urdf_root_pose.translation()).cwiseAbs().maxCoeff(), qdiff});
    Eigen::Index c = 8;
    for (const JointInfo& j : model.joints())
      if (j.type != JointType::Fixed)
        joint_diff = std::max(joint_diff, std::abs(trajectory.values(r, c++) - (j.coordinateScale * s.q(j.coordinate) + j.coordinateBias)));
  }

  auto agreement = [&](const std::string& what, double diff, double limit) {
    CheckRow row{what, kNaN, kNaN, diff, limit, "ok", diff <= limit};
    if (!row.ok) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "differs from the recomputation by %.3g (limit %.3g)", diff, limit);
      row.verdict = buf;
    }
    add(row, true);
  };
  agreement("sample times [s]", time_diff, 1e-12 * std::max(1.0, evaluator.t1()));
  agreement("report.json mu vs scenario", mu_diff, 0.0);
  agreement("forces.csv positions [m]", position_diff, 1e-10);
  agreement("forces.csv forces [N]", force_diff, 1e-9 * weight);
  agreement("forces.csv normals", normal_diff, 1e-12);
  agreement("trajectory.csv base pose", base_diff, 1e-10);
  agreement("trajectory.csv joints [rad]", joint_diff, 1e-10);

  // --- The dense check: recomputed, compared with report.json, and within its limits. ---
  ForceOptimizationResult result{SolverResults{}, force_spline};
  result.intervals = intervals;
  const DenseCheck dc = denseCheck(evaluator, input, result, times);
  out.dense_samples = dc.samples;
  const nlohmann::json& rdc = requireField(report, "dense_check", rp);
  const DenseCheckLimits limits;
  struct Quantity {
    const char* name;
    const char* key;
    double recomputed, csv, limit;
    bool upper;  // the value must stay <= limit (else >= limit)
    double tolerance;
  };
  const Quantity quantities[] = {
      {"max FED residual [N, N m]", "max_fed_residual", dc.max_fed_residual, csv_fed, limits.fed_relative * weight, true,
       1e-9 * weight},
      {"min normal force [N]", "min_normal_force", dc.min_normal_force, csv_min_fn, limits.min_margin, false, 1e-9 * weight},
      {"min cone margin mu f_n - |f_t| [N]", "min_cone_margin", dc.min_cone_margin, csv_min_margin, limits.min_margin, false,
       1e-9 * weight},
      {"max cone ratio |f_t| / (mu f_n)", "max_cone_ratio", dc.max_cone_ratio, csv_max_ratio, kNaN, true, 1e-9},
  };
  for (const Quantity& q : quantities) {
    CheckRow row{q.name, reportNumber(rdc, q.key, rp, "dense_check"), q.recomputed, q.csv, q.limit, "ok", true};
    const bool same = (row.reported == row.recomputed) || std::abs(row.reported - row.recomputed) <= q.tolerance;
    // The CSV holds the output times only, a subset of the dense samples: it can only be less extreme.
    const bool csv_inside = q.upper ? row.from_csv <= row.recomputed + q.tolerance : row.from_csv >= row.recomputed - q.tolerance;
    if (!same || !csv_inside) {
      row.ok = false;
      row.verdict = !same ? "report.json disagrees with the recomputation" : "forces.csv is more extreme than the dense check";
      add(row, true);
      continue;
    }
    if (!std::isnan(q.limit)) {
      const bool within = q.upper ? (row.recomputed <= q.limit && row.from_csv <= q.limit)
                                  : (row.recomputed >= q.limit && row.from_csv >= q.limit);
      if (!within) {
        row.ok = false;
        row.verdict = "violates the limit";
      }
    }
    add(row, false);
  }
  const std::optional<nlp::SolverStatus> status = nlp::parseStatus(out.status);
  CheckRow status_row{"status (must be solved)", kNaN, kNaN, kNaN, kNaN, out.status, status && nlp::isSolved(*status)};
  if (!status_row.ok) status_row.verdict = "not solved: " + out.status;
  add(status_row, false);
  return out;
}

std::string formatCheckTable(const OutputCheck& c) {
  std::string s;
  char line[512];
  auto num = [](double v) {
    char b[32];
    if (std::isnan(v)) return std::string("-");
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  std::snprintf(line, sizeof line, "%-36s %14s %14s %14s %14s  %s\n", "quantity", "report.json", "recomputed", "from CSV",
                "limit", "verdict");
  s += line;
  for (const CheckRow& r : c.rows) {
    std::snprintf(line, sizeof line, "%-36s %14s %14s %14s %14s  %s\n", r.quantity.c_str(), num(r.reported).c_str(),
                  num(r.recomputed).c_str(), num(r.from_csv).c_str(), num(r.limit).c_str(), r.verdict.c_str());
    s += line;
  }
  std::snprintf(line, sizeof line, "%d CSV samples, %d dense-check samples (output times + interval critical points)\n",
                c.csv_samples, c.dense_samples);
  s += line;
  return s;
}

}  // namespace contacto::io
