#include "contacto/io/check_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "contacto/contact/friction.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/io/check_trajectory.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solution_folder.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "contacto/nlp/solver_status.hpp"

namespace contacto::io {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Tolerances of the comparisons with the recomputation: the files hold 17 significant digits, so
/// what is written equals what is recomputed up to a few ulps of the values' scale.
constexpr double kGeometryTolerance = 1e-10;   ///< [m] positions, base pose, joints [rad]
constexpr double kUnitVectorTolerance = 1e-12; ///< normals
constexpr double kRelativeTolerance = 1e-9;    ///< forces and dense-check values, relative to the weight
constexpr double kExactTolerance = 1e-12;      ///< relative: numbers copied from the model or scenario

// ---- typed access to the JSON files (json_file.hpp): a wrong type or a missing key is a malformed file ----

/// report.json numbers: null stands for a non-finite value (JSON has none), +inf for ratios.
double reportNumber(const nlohmann::json& obj, const std::string& key, const std::string& file, const std::string& path) {
  const nlohmann::json& v = requireField(obj, key, file, path);
  if (v.is_null()) return kInf;
  return requireNumber(obj, key, file, path);
}

nlp::SolverStatus statusFromString(const std::string& name, const std::string& file) {
  if (const std::optional<nlp::SolverStatus> status = nlp::parseStatus(name)) return *status;
  throw InputError(file + ": status: unknown solver status '" + name + "'");
}

// ---- the steps of the check ----

/// Collects the table rows and the verdicts.
class CheckBuilder {
 public:
  explicit CheckBuilder(OutputCheck& out) : out_(out) {}

  /// A row that must hold for the files to agree with the recomputation (agreement) or for the
  /// solution to be valid.
  void add(CheckRow row, bool agreement) {
    if (!row.ok) {
      (agreement ? out_.agrees : out_.valid) = false;
      out_.problems.push_back(row.quantity + ": " + row.verdict);
    }
    out_.rows.push_back(std::move(row));
  }
  /// |file - recomputation| <= limit.
  void agreement(const std::string& what, double diff, double limit) {
    CheckRow row{what, kNaN, kNaN, diff, limit, "ok", diff <= limit};
    if (!row.ok) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "differs from the recomputation by %.3g (limit %.3g)", diff, limit);
      row.verdict = buf;
    }
    add(row, true);
  }
  /// A report.json fact (no tolerance beyond rounding) against the recomputation.
  void fact(const std::string& what, double reported, double recomputed) {
    const double diff = std::abs(reported - recomputed);
    CheckRow row{what, reported, recomputed, kNaN, kNaN, "ok",
                 diff <= kExactTolerance * std::max(1.0, std::abs(recomputed))};
    if (!row.ok) row.verdict = "report.json disagrees with the recomputation";
    add(row, true);
  }

 private:
  OutputCheck& out_;
};

/// Extremes of the dense-check quantities computed from forces.csv itself.
struct CsvExtremes {
  double fed = 0, min_fn = kInf, min_margin = kInf, max_ratio = 0;
};

/// forces.csv, trajectory.csv and surface_forces.csv against the recomputed tables, and the
/// Newton-Euler residual and cone margins from forces.csv's own numbers.
CsvExtremes compareCsvFiles(const SolutionFolder& f, ForceEvaluator& evaluator,
                            const std::vector<double>& times, const std::map<std::string, double>& mu, double weight,
                            CheckBuilder& check) {
  const OutputTables expected = sampleOutputs(f.input, evaluator, times);
  const auto requireShape = [&](const CsvTable& file, const CsvTable& want, const char* name) {
    if (file.columns != want.columns)
      throw InputError((f.dir / name).string() + ": the columns are not those of the scenario's contact points and joints (expected " +
                       std::to_string(want.columns.size()) + " columns: " + want.columns.front() + ", " +
                       want.columns[std::min<std::size_t>(1, want.columns.size() - 1)] + ", ...)");
    if (file.values.rows() != want.values.rows())
      throw InputError((f.dir / name).string() + ": " + std::to_string(file.values.rows()) + " rows, expected " +
                       std::to_string(want.values.rows()) + " (output rate " +
                       std::to_string(f.scenario.output.rate) + " Hz)");
  };
  requireShape(f.forces, expected.forces, "forces.csv");
  requireShape(f.trajectory, expected.trajectory, "trajectory.csv");
  requireShape(f.surface_forces, expected.surface_forces, "surface_forces.csv");

  double time_diff = 0, force_diff = 0, position_diff = 0, normal_diff = 0, joint_diff = 0, base_diff = 0;
  double surface_diff = 0, surface_invariant = 0;
  CsvExtremes x;
  ForceSample s;
  const std::size_t npoints = expected.points.size();
  for (Eigen::Index r = 0; r < f.forces.values.rows(); ++r) {
    const double t = times[static_cast<std::size_t>(r)];
    time_diff = std::max({time_diff, std::abs(f.forces.values(r, 0) - t), std::abs(f.trajectory.values(r, 0) - t),
                          std::abs(f.surface_forces.values(r, 0) - t)});
    evaluator.evaluate(t, s);
    Eigen::Matrix<double, 6, 1> wrench = -s.wrench_df;  // FED residual from the file's p and f
    for (std::size_t k = 0; k < npoints; ++k) {
      const auto o = static_cast<Eigen::Index>(1 + 9 * k);
      const Eigen::Vector3d p = f.forces.values.row(r).segment<3>(o).transpose();
      const Eigen::Vector3d fw = f.forces.values.row(r).segment<3>(o + 3).transpose();
      const Eigen::Vector3d n = f.forces.values.row(r).segment<3>(o + 6).transpose();
      position_diff = std::max(position_diff, (p - s.points[k].position).cwiseAbs().maxCoeff());
      force_diff = std::max(force_diff, (fw - s.points[k].force).cwiseAbs().maxCoeff());
      normal_diff = std::max(normal_diff, (n - s.points[k].normal_inward).cwiseAbs().maxCoeff());
      wrench.head<3>() += fw;
      wrench.tail<3>() += p.cross(fw);
      const double m = mu.at(s.points[k].contact);
      const double fn = normalFunction(n, fw);
      x.min_fn = std::min(x.min_fn, fn);
      x.min_margin = std::min(x.min_margin, coneMargin(m, n, fw));
      x.max_ratio = std::max(x.max_ratio, coneRatio(m, n, fw));
      // surface_forces.csv: the same force in the surface frame (t1, t2, n): equal to the
      // recomputation, and (a rotation keeps lengths, n is the frame's third axis) of the same
      // length and normal component as forces.csv's.
      const Eigen::Vector3d surface_force =
          f.surface_forces.values.row(r).segment<3>(static_cast<Eigen::Index>(1 + 3 * k)).transpose();
      const Eigen::Vector3d surface_force_expected =
          expected.surface_forces.values.row(r).segment<3>(static_cast<Eigen::Index>(1 + 3 * k)).transpose();
      surface_diff = std::max(surface_diff, (surface_force - surface_force_expected).cwiseAbs().maxCoeff());
      surface_invariant =
          std::max({surface_invariant, std::abs(surface_force.norm() - fw.norm()), std::abs(surface_force.z() - fn)});
    }
    x.fed = std::max(x.fed, wrench.cwiseAbs().maxCoeff());
    base_diff = std::max(base_diff, (f.trajectory.values.row(r).segment<7>(1) - expected.trajectory.values.row(r).segment<7>(1))
                                        .cwiseAbs()
                                        .maxCoeff());
    const Eigen::Index nj = f.trajectory.values.cols() - 8;
    if (nj > 0)
      joint_diff = std::max(joint_diff, (f.trajectory.values.row(r).tail(nj) - expected.trajectory.values.row(r).tail(nj))
                                            .cwiseAbs()
                                            .maxCoeff());
  }
  check.agreement("sample times [s]", time_diff, 1e-12 * std::max(1.0, evaluator.t1()));
  check.agreement("forces.csv positions [m]", position_diff, kGeometryTolerance);
  check.agreement("forces.csv forces [N]", force_diff, kRelativeTolerance * weight);
  check.agreement("forces.csv normals", normal_diff, kUnitVectorTolerance);
  check.agreement("surface_forces.csv forces [N]", surface_diff, kRelativeTolerance * weight);
  check.agreement("surface_forces.csv vs forces.csv [N]", surface_invariant, kRelativeTolerance * weight);
  check.agreement("trajectory.csv base pose", base_diff, kGeometryTolerance);
  check.agreement("trajectory.csv joints [rad]", joint_diff, kGeometryTolerance);
  return x;
}

/// report.json's numbers that are facts of the model and the scenario, and the contacts it lists.
std::map<std::string, double> compareReportFacts(const SolutionFolder& f, double weight,
                                                 CheckBuilder& check) {
  const std::string& rp = f.report_file;
  const ContactSet& contacts = f.input.contacts;
  check.fact("report.json mass_kg", requireNumber(f.report, "mass_kg", rp, ""), f.input.model->totalMass());
  check.fact("report.json weight_n", requireNumber(f.report, "weight_n", rp, ""), weight);
  check.fact("solution.json output_rate_hz", requireNumber(f.solution, "output_rate_hz", f.solution_file, ""),
             f.scenario.output.rate);
  std::map<std::string, double> mu;
  double mu_diff = 0, point_diff = 0, normal_diff = 0;
  bool same_links = true;
  const nlohmann::json& listed = requireArray(f.report, "contacts", rp, "");
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const std::string path = "contacts[" + std::to_string(i) + "]";
    const nlohmann::json& c = listed[i];
    if (!c.is_object()) throw InputError(rp + ": " + path + ": expected a map");
    const std::string name = requireString(c, "name", rp, path);
    const Eigen::Index si = contacts.find(name);
    if (si < 0) throw InputError(rp + ": " + path + ".name: no contact '" + name + "' in the scenario");
    if (mu.count(name)) throw InputError(rp + ": " + path + ".name: contact '" + name + "' listed twice");
    const ContactSurface& surface = contacts.surface(si);
    mu[name] = requireNumber(c, "mu", rp, path);
    mu_diff = std::max(mu_diff, std::abs(mu[name] - surface.mu));
    same_links = same_links && requireString(c, "link", rp, path) == surface.link &&
                 requireBool(c, "root", rp, path) == (surface.name == contacts.root().name);
    const nlohmann::json& points = requireArray(c, "points", rp, path);
    if (static_cast<Eigen::Index>(points.size()) != surface.points.cols())
      throw InputError(rp + ": " + path + ".points: " + std::to_string(points.size()) + " points, the surface has " +
                       std::to_string(surface.points.cols()));
    for (std::size_t k = 0; k < points.size(); ++k)
      point_diff = std::max(point_diff, (vector3FromJson(points[k], rp + ": " + path + ".points") -
                                         surface.points.col(static_cast<Eigen::Index>(k)))
                                            .cwiseAbs()
                                            .maxCoeff());
    normal_diff = std::max(normal_diff, (vector3FromJson(requireField(c, "inward_normal", rp, path), rp + ": " + path + ".inward_normal") -
                                         surface.inwardNormal())
                                            .cwiseAbs()
                                            .maxCoeff());
  }
  for (Eigen::Index si = 0; si < static_cast<Eigen::Index>(contacts.surfaces().size()); ++si)
    if (!mu.count(contacts.surface(si).name))
      throw InputError(rp + ": contacts: no entry for contact '" + contacts.surface(si).name + "'");
  check.agreement("report.json mu vs scenario", mu_diff, 0.0);
  check.agreement("report.json contact points [m]", point_diff, kGeometryTolerance);
  check.agreement("report.json contact normals", normal_diff, kUnitVectorTolerance);
  check.add(CheckRow{"report.json contact links and root", kNaN, kNaN, kNaN, kNaN,
                     same_links ? "ok" : "report.json disagrees with the scenario", same_links},
            true);
  return mu;
}

/// The dense check recomputed, compared with report.json's, and within its limits.
void compareDenseCheck(const SolutionFolder& f, const DenseCheck& dc, const CsvExtremes& csv, double weight,
                       CheckBuilder& check) {
  const std::string& rp = f.report_file;
  const nlohmann::json& rdc = requireField(f.report, "dense_check", rp, "");
  if (!rdc.is_object()) throw InputError(rp + ": dense_check: expected a map");
  const DenseCheckLimits limits;
  check.fact("report.json dense_check.fed_residual_limit", requireNumber(rdc, "fed_residual_limit", rp, "dense_check"),
             limits.fed_relative * weight);
  check.fact("report.json dense_check.margin_limit", requireNumber(rdc, "margin_limit", rp, "dense_check"),
             limits.min_margin);
  check.fact("report.json dense_check.samples", requireNumber(rdc, "samples", rp, "dense_check"), dc.samples);
  const bool passes = denseCheckPasses(dc, weight, limits);
  const bool reported_pass = requireBool(rdc, "passed", rp, "dense_check");
  check.add(CheckRow{"report.json dense_check.passed", reported_pass ? 1.0 : 0.0, passes ? 1.0 : 0.0, kNaN, kNaN,
                     reported_pass == passes ? "ok" : "report.json disagrees with the recomputation",
                     reported_pass == passes},
            true);
  struct Quantity {
    const char* name;
    const char* key;
    double recomputed, csv, limit;
    bool upper;  // the value must stay <= limit (else >= limit)
    double tolerance;
  };
  const Quantity quantities[] = {
      {"max FED residual [N, N m]", "max_fed_residual", dc.max_fed_residual, csv.fed, limits.fed_relative * weight, true,
       kRelativeTolerance * weight},
      {"min normal force [N]", "min_normal_force", dc.min_normal_force, csv.min_fn, limits.min_margin, false,
       kRelativeTolerance * weight},
      {"min cone margin mu f_n - |f_t| [N]", "min_cone_margin", dc.min_cone_margin, csv.min_margin, limits.min_margin,
       false, kRelativeTolerance * weight},
      {"max cone ratio |f_t| / (mu f_n)", "max_cone_ratio", dc.max_cone_ratio, csv.max_ratio, kNaN, true, 1e-9},
  };
  for (const Quantity& q : quantities) {
    CheckRow row{q.name, reportNumber(rdc, q.key, rp, "dense_check"), q.recomputed, q.csv, q.limit, "ok", true};
    const bool same = (row.reported == row.recomputed) || std::abs(row.reported - row.recomputed) <= q.tolerance;
    // The CSV holds the output times only, a subset of the dense samples: it can only be less extreme.
    const bool csv_inside = q.upper ? row.from_csv <= row.recomputed + q.tolerance : row.from_csv >= row.recomputed - q.tolerance;
    if (!same || !csv_inside) {
      row.ok = false;
      row.verdict = !same ? "report.json disagrees with the recomputation" : "forces.csv is more extreme than the dense check";
      check.add(row, true);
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
    check.add(row, false);
  }
}

}  // namespace

OutputCheck checkOutputDirectory(const fs::path& dir) {
  const SolutionFolder f = loadSolutionFolder(dir);
  const double weight = f.input.model->weight();
  ForceEvaluator evaluator(f.input, f.force_spline);

  OutputCheck out;
  out.status = f.status;
  const nlp::SolverStatus status = statusFromString(out.status, f.report_file);
  CheckBuilder check(out);
  const std::map<std::string, double> mu = compareReportFacts(f, weight, check);
  const std::vector<double> times = outputTimes(evaluator.t0(), evaluator.t1(), f.scenario.output.rate);
  out.csv_samples = static_cast<int>(times.size());
  const CsvExtremes csv = compareCsvFiles(f, evaluator, times, mu, weight, check);

  ForceOptimizationResult result{SolverResults{}, f.force_spline};
  result.intervals = f.intervals;
  const DenseCheck dc = denseCheck(evaluator, f.input, result, times);
  out.dense_samples = dc.samples;
  compareDenseCheck(f, dc, csv, weight, check);
  if (f.scenario.motion.source == MotionSource::Optimized)  // the motion's own check (io/check_trajectory.hpp)
    checkTrajectoryOutputs({&f.scenario, &f.input, &evaluator, f.intervals, times, &f.report, f.report_file, &f.forces,
                            f.torques ? &*f.torques : nullptr, dir},
                           [&](CheckRow row, bool agreement) { check.add(std::move(row), agreement); });

  const bool solved = nlp::isSolved(status);
  check.add(CheckRow{"status (must be solved)", kNaN, kNaN, kNaN, kNaN, solved ? out.status : "not solved: " + out.status,
                     solved},
            false);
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
  std::snprintf(line, sizeof line, "%-42s %14s %14s %14s %14s  %s\n", "quantity", "report.json", "recomputed", "from CSV",
                "limit", "verdict");
  s += line;
  for (const CheckRow& r : c.rows) {
    std::snprintf(line, sizeof line, "%-42s %14s %14s %14s %14s  %s\n", r.quantity.c_str(), num(r.reported).c_str(),
                  num(r.recomputed).c_str(), num(r.from_csv).c_str(), num(r.limit).c_str(), r.verdict.c_str());
    s += line;
  }
  std::snprintf(line, sizeof line, "%d CSV samples, %d dense-check samples (output times + interval critical points)\n",
                c.csv_samples, c.dense_samples);
  s += line;
  return s;
}

}  // namespace contacto::io
