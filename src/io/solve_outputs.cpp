#include "contacto/io/solve_outputs.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/output_folder.hpp"
#include "contacto/core/error.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"

namespace contacto::io {

namespace fs = std::filesystem;

namespace {

nlohmann::json vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v(i));
  return j;
}

/// A number JSON can hold: non-finite values become null (JSON has no inf / nan).
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

nlohmann::json diagnosisJson(const FrictionDiagnosis& d) {
  int refined = 0;
  for (const InstantDiagnosis& i : d.instants) refined += i.refined;
  return nlohmann::json{{"per_instant_feasible", d.per_instant_feasible},
                        {"scenario_mu", d.scenario_mu},
                        {"max_instant_mu", number(d.max_instant_mu)},  // null: no forces at some instant
                        {"t_max_instant_mu", d.t_max_instant_mu},
                        {"forces_exist", d.forces_exist},
                        {"worst_instants", d.worst_instants},
                        {"infeasible_instants", d.infeasible_instants},
                        {"not_converged_instants", d.not_converged_instants},
                        {"suggested_control_points", d.suggested_control_points},
                        {"advice", d.advice},
                        {"instants", static_cast<int>(d.instants.size())},
                        {"refined_maxima", refined},
                        {"time_s", d.time_s}};
}

nlohmann::json fitErrorJson(const MotionFit& fit, double time_offset) {
  auto one = [&](const MotionFitError& e) {
    return nlohmann::json{{"max_joint_rad", number(e.max_joint_rad)},
                          {"joint", e.joint},
                          {"t_joint_s", number(e.t_joint + time_offset)},
                          {"max_base_m", number(e.max_base_m)},
                          {"t_base_m_s", number(e.t_base_m + time_offset)},
                          {"max_base_rad", number(e.max_base_rad)},
                          {"t_base_rad_s", number(e.t_base_rad + time_offset)},
                          {"max_acceleration_error", number(e.max_acceleration_error)},
                          {"acceleration_joint", e.acceleration_joint},
                          {"t_acceleration_s", number(e.t_acceleration + time_offset)},
                          {"max_data_acceleration", number(e.max_data_acceleration)},
                          {"acceleration_samples", e.acceleration_samples}};
  };
  nlohmann::json j = one(fit.error);
  j["control_points"] = fit.spline.numControlPoints();
  j["refinements"] = fit.refinements;
  j["initial"] = one(fit.initial_error);
  j["initial"]["control_points"] = fit.initial_control_points;
  return j;
}

std::vector<double> outputTimes(double t0, double t1, double rate) {
  if (!(std::isfinite(rate) && rate > 0.0)) throw NumericError("outputTimes: rate must be > 0");
  if (!(std::isfinite(t0) && std::isfinite(t1) && t1 > t0)) throw NumericError("outputTimes: need t0 < t1");
  const double span = (t1 - t0) * rate;
  // Whole steps that fit (a tolerance absorbs T * rate = 2199.9999999999995 for T = 2.2 s, 1 kHz).
  const long n = static_cast<long>(std::floor(span + 1e-9));
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(n) + 2);
  for (long i = 0; i <= n; ++i) times.push_back(std::min(t1, t0 + static_cast<double>(i) / rate));
  if (t1 - times.back() > 1e-9 / rate) times.push_back(t1);
  else times.back() = t1;
  return times;
}

std::vector<std::string> trajectoryColumns(const Model& model) {
  std::vector<std::string> c{"t", "base.x", "base.y", "base.z", "base.qw", "base.qx", "base.qy", "base.qz"};
  for (const JointInfo& j : model.joints())
    if (j.type != JointType::Fixed) c.push_back(j.name);
  return c;
}

std::vector<std::string> forceColumns(const std::vector<std::pair<std::string, int>>& points) {
  std::vector<std::string> c{"t"};
  for (const auto& [name, i] : points)
    for (const char* s : {"px", "py", "pz", "fx", "fy", "fz", "nx", "ny", "nz"})
      c.push_back(name + "." + std::to_string(i) + "." + s);
  return c;
}

std::vector<std::string> surfaceForceColumns(const std::vector<std::pair<std::string, int>>& points) {
  std::vector<std::string> c{"t"};
  for (const auto& [name, i] : points)
    for (const char* s : {"ft1", "ft2", "fn"}) c.push_back(name + "." + std::to_string(i) + "." + s);
  return c;
}

OutputTables sampleOutputs(const ForceOptimizationInput& input, ForceEvaluator& evaluator,
                           const std::vector<double>& times) {
  const Model& model = *input.model;
  OutputTables out;
  ForceSample s;
  if (times.empty()) throw NumericError("sampleOutputs: no times");
  evaluator.evaluate(times.front(), s);
  for (const PointSample& p : s.points) out.points.emplace_back(p.contact, p.index);
  out.trajectory.columns = trajectoryColumns(model);
  out.forces.columns = forceColumns(out.points);
  out.surface_forces.columns = surfaceForceColumns(out.points);
  const auto rows = static_cast<Eigen::Index>(times.size());
  out.trajectory.values.resize(rows, static_cast<Eigen::Index>(out.trajectory.columns.size()));
  out.forces.values.resize(rows, static_cast<Eigen::Index>(out.forces.columns.size()));
  out.surface_forces.values.resize(rows, static_cast<Eigen::Index>(out.surface_forces.columns.size()));

  // Surface frames in the world need the link rotations: forward kinematics from the same fixed root.
  const FixedRoot root(model, input.root_link, input.root_pose);
  Data<double> data(model);
  std::vector<std::size_t> point_link;
  std::vector<Eigen::Matrix3d> point_axes;  // surface axes (t1, t2, n) in the link frame
  for (const auto& [name, i] : out.points) {
    const Eigen::Index si = input.contacts.find(name);
    if (si < 0) throw NumericError("sampleOutputs: evaluator point of unknown contact '" + name + "'");
    point_link.push_back(model.linkIndex(input.contacts.surface(si).link));
    point_axes.push_back(input.contacts.surface(si).axes);
  }

  for (Eigen::Index r = 0; r < rows; ++r) {
    const double t = times[static_cast<std::size_t>(r)];
    evaluator.evaluate(t, s);
    if (s.points.size() != out.points.size()) throw NumericError("sampleOutputs: point count changed over time");
    // trajectory.csv: base pose (quaternion with qw >= 0) and every non-fixed URDF joint.
    auto tr = out.trajectory.values.row(r);
    tr(0) = t;
    tr.segment<3>(1) = s.urdf_root_pose.translation();
    Eigen::Quaterniond q(s.urdf_root_pose.linear());
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    tr(4) = q.w();
    tr(5) = q.x();
    tr(6) = q.y();
    tr(7) = q.z();
    Eigen::Index c = 8;
    for (const JointInfo& j : model.joints())
      if (j.type != JointType::Fixed) tr(c++) = j.coordinate_scale * s.q(j.coordinate) + j.coordinate_bias;

    forwardKinematics(model, root, data, s.q);
    auto fr = out.forces.values.row(r);
    auto sr = out.surface_forces.values.row(r);
    fr(0) = t;
    sr(0) = t;
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      const PointSample& p = s.points[k];
      const auto o = static_cast<Eigen::Index>(1 + 9 * k);
      fr.segment<3>(o) = p.position;
      fr.segment<3>(o + 3) = p.force;
      fr.segment<3>(o + 6) = p.normal_inward;
      const Eigen::Matrix3d axes = framePose(model, data, point_link[k]).rotation * point_axes[k];
      sr.segment<3>(static_cast<Eigen::Index>(1 + 3 * k)) = axes.transpose() * p.force;
    }
  }
  return out;
}

bool denseCheckPasses(const DenseCheck& dc, double weight, const DenseCheckLimits& limits) {
  return dc.max_fed_residual <= limits.fed_relative * weight && dc.min_cone_margin >= limits.min_margin &&
         dc.min_normal_force >= limits.min_margin;
}

nlohmann::json splineToJson(const BSpline& b) {
  nlohmann::json j;
  j["degree"] = b.degree();
  j["dimension"] = b.dimension();
  j["knots"] = b.knots();
  nlohmann::json cps = nlohmann::json::array();
  for (int i = 0; i < b.numControlPoints(); ++i) cps.push_back(vec(b.controlPoints().col(i)));
  j["control_points"] = cps;
  return j;
}

BSpline splineFromJson(const nlohmann::json& j, const std::string& what) {
  try {
    const int degree = j.at("degree").get<int>();
    const auto knots = j.at("knots").get<std::vector<double>>();
    const auto& cps = j.at("control_points");
    if (!cps.is_array() || cps.empty()) throw InputError(what + ".control_points: expected a non-empty list");
    const auto d = static_cast<Eigen::Index>(cps.at(0).size());
    Eigen::MatrixXd P(d, static_cast<Eigen::Index>(cps.size()));
    for (std::size_t i = 0; i < cps.size(); ++i) {
      const auto col = cps[i].get<std::vector<double>>();
      if (static_cast<Eigen::Index>(col.size()) != d)
        throw InputError(what + ".control_points[" + std::to_string(i) + "]: expected " + std::to_string(d) + " numbers");
      for (Eigen::Index r = 0; r < d; ++r) P(r, static_cast<Eigen::Index>(i)) = col[static_cast<std::size_t>(r)];
    }
    return BSpline(degree, knots, P);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
}

nlohmann::json makeReport(const SolveRun& run, const OutputTables& tables) {
  const Scenario& sc = *run.scenario;
  const ForceOptimizationInput& in = run.problem->input;
  const ForceOptimizationResult& r = *run.result;
  const Model& model = *in.model;
  const double weight = model.weight();
  nlohmann::json j;
  j["status"] = std::string(nlp::toString(r.solver.status));
  j["method"] = toString(in.settings.formulation);
  j["iterations"] = r.solver.iterations;
  j["solve_time_s"] = r.solve_time_s;
  j["setup_time_s"] = r.setup_time_s;
  j["solve_cpu_time_s"] = r.solve_cpu_time_s;  // CPU time of the solving thread (the wall times above
  j["setup_cpu_time_s"] = r.setup_cpu_time_s;  // depend on the machine's load)
  j["variables"] = r.variables;
  j["constraints"] = r.constraints;
  j["intervals"] = static_cast<int>(r.intervals.size());
  j["taylor_order"] = in.settings.taylor_order;
  j["objective"] = number(r.solver.objective);
  j["strategy"] = toString(r.strategy);
  j["exchange_rounds"] = r.exchange_rounds;
  // What solved it (sampled / hull: the fixed-row QP, or IPOPT after it where a cone row was
  // violated at the QP's optimum; docs/forces.md "Sampled and hull").
  j["solve_path"] = toString(r.solve_path);
  j["fixed_row_qp_changes"] = r.fixed_row_qp_changes;
  j["constraint_margin"] = in.settings.constraint_margin;
  j["taylor_min_margin"] = number(r.taylor_min_margin);

  // Contacts in the order of the CSV columns (the evaluator's point order).
  nlohmann::json contacts = nlohmann::json::array();
  std::string current;
  for (const auto& [name, i] : tables.points) {
    if (name == current) continue;
    current = name;
    const ContactSurface& s = in.contacts.surface(in.contacts.find(name));
    nlohmann::json c;
    c["name"] = s.name;
    c["link"] = s.link;
    c["mu"] = s.mu;
    c["root"] = s.name == in.contacts.root().name;
    c["points"] = nlohmann::json::array();
    for (Eigen::Index k = 0; k < s.points.cols(); ++k) c["points"].push_back(vec(s.points.col(k)));
    c["inward_normal"] = vec(s.inwardNormal());
    contacts.push_back(c);
  }
  j["contacts"] = contacts;

  nlohmann::json dc;
  dc["max_fed_residual"] = number(run.dense.max_fed_residual);
  dc["min_normal_force"] = number(run.dense.min_normal_force);
  dc["min_cone_margin"] = number(run.dense.min_cone_margin);
  dc["max_cone_ratio"] = number(run.dense.max_cone_ratio);
  dc["t_min_cone_margin"] = number(run.dense.t_min_cone_margin);
  dc["samples"] = run.dense.samples;
  dc["fed_residual_limit"] = 1e-9 * weight;
  dc["margin_limit"] = DenseCheckLimits{}.min_margin;
  dc["passed"] = denseCheckPasses(run.dense, weight);
  j["dense_check"] = dc;
  if (run.certificate) j["certificate"] = *run.certificate;

  // Provenance and context (extra fields).
  j["scenario"] = sc.path.string();
  j["scenario_name"] = sc.name;
  j["robot"] = {{"urdf", sc.robot.urdf.string()}, {"name", model.name()}, {"nq", model.nq()}};
  j["mass_kg"] = model.totalMass();
  j["weight_n"] = weight;
  j["root_link"] = in.root_link;
  j["friction"] = toString(in.settings.friction);
  j["force_spline"] = {{"degree", in.settings.force_degree},
                       {"control_points", in.settings.force_control_points},
                       {"dimension", static_cast<int>(in.contacts.reducedDimension())}};
  nlohmann::json ivs = nlohmann::json::array();
  for (const auto& [a, b] : r.intervals) ivs.push_back({a, b});
  j["interval_list"] = ivs;
  j["solver"] = {{"message", r.solver.message},
                 {"tolerance", in.solver.tolerance},
                 {"max_iterations", in.solver.max_iterations},
                 {"time_limit_s", in.solver.max_cpu_time},
                 {"hessian", in.solver.hessian == nlp::HessianMode::Exact ? "exact" : "limited-memory"},
                 {"max_constraint_violation", number(r.solver.max_constraint_violation)}};
  nlohmann::json motion;
  motion["source"] = sc.motion.source == MotionSource::Generated ? "generated" : "csv";
  if (sc.motion.source == MotionSource::Generated) motion["kind"] = sc.motion.generated.kind;
  else motion["file"] = sc.motion.csv.file.string();
  motion["duration_s"] = in.motion.t1() - in.motion.t0();
  motion["time_s"] = run.problem->motion_time_s;
  motion["control_points"] = in.motion.numControlPoints();
  motion["degree"] = in.motion.degree();
  if (run.problem->generated) {
    const MotionCheck& mc = run.problem->generated->check;
    motion["check"] = {{"max_position_drift_m", mc.max_position_drift},
                       {"max_orientation_drift_rad", mc.max_orientation_drift},
                       {"max_com_error_m", mc.max_com_error},
                       {"max_joint_limit_violation", mc.max_joint_limit_violation}};
  }
  if (run.problem->csv_fit) motion["fit_error"] = fitErrorJson(*run.problem->csv_fit, run.problem->csv_time_offset);
  j["motion"] = motion;
  nlohmann::json ov = nlohmann::json::object();
  if (run.overrides.formulation) ov["formulation"] = *run.overrides.formulation;
  if (run.overrides.mu) ov["mu"] = *run.overrides.mu;
  j["overrides"] = ov;
  j["output_rate_hz"] = sc.output.rate;
  j["output_samples"] = static_cast<int>(run.times.size());
  if (run.diagnosis) j["diagnosis"] = diagnosisJson(*run.diagnosis);
  return j;
}

nlohmann::json makeSolution(const SolveRun& run) {
  const Scenario& sc = *run.scenario;
  const ForceOptimizationInput& in = run.problem->input;
  nlohmann::json j;
  j["format"] = "contacto-solution-1";
  j["scenario_file"] = sc.path.string();
  j["scenario_dir"] = sc.path.parent_path().string();
  j["scenario_yaml"] = readText(sc.path);
  nlohmann::json ov = nlohmann::json::object();
  if (run.overrides.formulation) ov["formulation"] = *run.overrides.formulation;
  if (run.overrides.mu) ov["mu"] = *run.overrides.mu;
  j["overrides"] = ov;
  j["root_link"] = in.root_link;
  nlohmann::json R = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) R.push_back(vec(in.root_pose.linear().row(r).transpose()));
  j["root_pose"] = {{"rotation", R}, {"translation", vec(in.root_pose.translation())}};
  j["joint_names"] = in.model->jointNames();
  j["motion_spline"] = splineToJson(in.motion);
  j["force_spline"] = splineToJson(run.result->force_spline);
  nlohmann::json ivs = nlohmann::json::array();
  for (const auto& [a, b] : run.result->intervals) ivs.push_back({a, b});
  j["intervals"] = ivs;
  j["output_rate_hz"] = sc.output.rate;
  return j;
}

FigureResult writeSolveOutputs(const fs::path& dir, const SolveRun& run, const fs::path& plot_script,
                               const ExtraOutputs& extra) {
  ForceEvaluator evaluator(run.problem->input, run.result->force_spline);
  const OutputTables tables = sampleOutputs(run.problem->input, evaluator, run.times);
  return writeSolveOutputs(dir, run, tables, makeReport(run, tables), plot_script, extra);
}

FigureResult writeSolveOutputs(const fs::path& dir, const SolveRun& run, const OutputTables& tables, nlohmann::json report,
                               const fs::path& plot_script, const ExtraOutputs& extra) {
  const nlohmann::json solution = makeSolution(run);
  FigureResult figures;
  OutputFolderRules rules;
  rules.input_folders = {run.scenario->path.parent_path()};
  writeDirectoryAtomically(dir, rules, [&](const fs::path& tmp) {
    writeJson(tmp / "report.json", report);
    writeJson(tmp / "solution.json", solution);
    for (const auto& [name, table] : {std::pair<const char*, const CsvTable*>{"trajectory.csv", &tables.trajectory},
                                      std::pair<const char*, const CsvTable*>{"forces.csv", &tables.forces},
                                      std::pair<const char*, const CsvTable*>{"surface_forces.csv", &tables.surface_forces}})
      writeFileAtomically(tmp / name, [t = table](std::ostream& out) { writeCsv(out, *t); });  // clang 14: no binding captures
    fs::copy_file(run.scenario->path, tmp / "scenario.yaml");
    if (run.scenario->output.figures) {
      figures = makeFigures(plot_script, tmp);
    } else {
      figures.note = "figures disabled (output.figures: false)";
    }
    report["figures"] = {{"made", figures.made}, {"files", figures.files}, {"note", figures.note}};
    if (extra) extra(tmp, report);
    writeJson(tmp / "report.json", report);
  });
  return figures;
}

}  // namespace contacto::io
