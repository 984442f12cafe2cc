#include "contacto/io/scenario_problem.hpp"

#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/core/error.hpp"
#include "contacto/core/number_text.hpp"
#include "contacto/io/input_limits.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/motion/joint_motion.hpp"
#include "contacto/motion/motion_csv.hpp"

namespace contacto::io {

namespace {

/// "<scenario file>: <field>: <message>".
[[noreturn]] void fail(const Scenario& s, const std::string& field, const std::string& message) {
  throw InputError(s.path.string() + ": " + field + ": " + message);
}

/// Re-throws an InputError of a lower layer under the scenario field it came from.
template <class F>
auto underField(const Scenario& s, const std::string& field, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    fail(s, field, e.what());
  }
}

/// A number as typed ("1e+308", "0"), not std::to_string's fixed notation.
std::string formatForMessage(double v) { return formatDouble(v, "%g"); }

}  // namespace

Scenario applyOverrides(Scenario s, const ScenarioOverrides& o) {
  if (o.formulation) {
    bool known = false;
    std::string names;
    for (const auto& n : formulationNames()) {
      known = known || n == *o.formulation;
      names += (names.empty() ? "" : ", ") + n;
    }
    if (!known) throw InputError("--formulation: expected one of " + names + ", got '" + *o.formulation + "'");
    s.constraints.formulation = *o.formulation;
  }
  if (o.mu) {
    if (!(*o.mu >= kMinFriction && *o.mu <= kMaxFriction))
      throw InputError("--mu: expected a number > 0 (a friction coefficient in [1e-6, 1000]), got " +
                       formatForMessage(*o.mu));
    s.contacts.mu = *o.mu;
    s.contacts.surface_mu.clear();
  }
  return s;
}

ForceProblemSettings forceProblemSettings(const Scenario& s) {
  ForceProblemSettings settings;
  settings.force_degree = s.forces.degree;
  settings.force_control_points = s.forces.control_points;
  settings.regularization = s.forces.regularization;
  settings.max_interval_length = s.intervals.max_length;
  settings.taylor_order = s.constraints.taylor_order;
  settings.formulation = underField(s, "constraints.formulation", [&] { return parseFormulation(s.constraints.formulation); });
  settings.samples_per_interval = s.constraints.samples_per_interval;
  settings.friction = s.constraints.friction == "pyramid" ? FrictionModel::Pyramid : FrictionModel::ExactCone;
  settings.strategy = s.constraints.strategy == "direct" ? ContinuousStrategy::Direct : ContinuousStrategy::Exchange;
  settings.constraint_margin = s.constraints.margin;
  underField(s, "forces", [&] { validate(settings); });
  return settings;
}

SolverSettings solverSettings(const Scenario& s) {
  SolverSettings solver;
  solver.tolerance = s.solver.tolerance;
  solver.acceptable_tolerance = s.solver.acceptable_tolerance;
  solver.max_iterations = s.solver.max_iterations;
  solver.max_cpu_time = s.solver.time_limit;
  solver.print_level = s.solver.print_level;
  solver.hessian = s.solver.hessian == "exact" ? nlp::HessianMode::Exact : nlp::HessianMode::LimitedMemory;
  return solver;
}

ScenarioSetup buildScenarioSetup(const Scenario& s) {
  auto model = std::make_shared<const Model>(
      underField(s, "robot.urdf", [&] { return Model::fromUrdfFile(s.robot.urdf.string()); }));
  const Eigen::VectorXd q_ref = underField(s, "robot.posture", [&] { return loadPosture(*model, s.robot.posture.string()); });

  // Contacts: the file's surfaces (mu set per surface below), selected and ordered by the scenario.
  std::vector<ContactSurface> all =
      underField(s, "contacts.file", [&] { return loadContactSurfaces(s.contacts.file.string(), 1.0); });
  std::string available;
  for (const auto& c : all) available += (available.empty() ? "" : ", ") + c.name;
  std::vector<ContactSurface> chosen;
  if (s.contacts.surfaces.empty()) {
    chosen = all;
  } else {
    for (std::size_t i = 0; i < s.contacts.surfaces.size(); ++i) {
      const std::string& name = s.contacts.surfaces[i];
      bool found = false;
      for (const auto& c : all)
        if (c.name == name) {
          chosen.push_back(c);
          found = true;
        }
      if (!found)
        fail(s, "contacts.surfaces[" + std::to_string(i) + "]",
             "no surface '" + name + "' in " + s.contacts.file.string() + " (it has: " + available + ")");
    }
  }
  bool root_found = false;
  for (auto& c : chosen) {
    root_found = root_found || c.name == s.contacts.root;
    if (!model->hasLink(c.link))
      fail(s, "contacts.file", "surface '" + c.name + "' is attached to link '" + c.link + "', which is not a link of " +
                                   s.robot.urdf.string());
    const std::optional<double> mu = s.contacts.muOf(c.name);
    if (!mu) fail(s, "contacts.mu", "no friction coefficient for surface '" + c.name + "'");
    c.mu = *mu;
  }
  if (!root_found)
    fail(s, "contacts.root", "no surface '" + s.contacts.root + "' among the contact surfaces (" + available + ")");
  ContactSet contacts = underField(s, s.contacts.scale == 1.0 ? "contacts.root" : "contacts.root, contacts.scale", [&] {
    ContactSet set(chosen, s.contacts.root, s.contacts.file.string());
    return s.contacts.scale == 1.0 ? set : set.scaled(s.contacts.scale);
  });

  return ScenarioSetup{std::move(model), std::move(contacts), forceProblemSettings(s), solverSettings(s), q_ref};
}

void checkFixedIntervals(const Scenario& s, const BSpline& motion, const ForceProblemSettings& settings) {
  const std::vector<double>& b = s.intervals.boundaries;
  if (b.empty()) return;
  const std::string field = "intervals.boundaries";
  const double T = motion.t1();
  if (std::abs(b.back() - T) > 1e-9 * std::max(1.0, T))
    fail(s, field, "the last boundary " + std::to_string(b.back()) + " must be the motion's duration " +
                       std::to_string(T) + " s");
  const BSpline force_template(settings.force_degree,
                               BSpline::clampedUniformKnots(settings.force_degree, settings.force_control_points,
                                                            motion.t0(), motion.t1()),
                               Eigen::MatrixXd::Zero(1, settings.force_control_points));
  const double eps = 1e-9 * std::max(1.0, T);
  for (const auto& [spline, what] : {std::pair<const BSpline*, const char*>{&motion, "motion (q) spline"},
                                     std::pair<const BSpline*, const char*>{&force_template, "force (f~) spline"}})
    for (const double k : spline->breakpoints())
      for (std::size_t i = 0; i + 1 < b.size(); ++i)
        if (k > b[i] + eps && k < b[i + 1] - eps)
          fail(s, field + "[" + std::to_string(i) + "]",
               "interval [" + std::to_string(b[i]) + ", " + std::to_string(b[i + 1]) + "] straddles the knot " +
                   std::to_string(k) + " of the " + what +
                   ": every knot must be a boundary, so that each spline is one polynomial per interval");
  for (std::size_t i = 0; i + 1 < b.size(); ++i)
    if (b[i + 1] - b[i] > s.intervals.max_length + eps)
      fail(s, field + "[" + std::to_string(i) + "]",
           "interval [" + std::to_string(b[i]) + ", " + std::to_string(b[i + 1]) + "] is longer than intervals.max_length = " +
               std::to_string(s.intervals.max_length) + " s");
}

ForceOptimizationInput assembleInput(const Scenario& s, ScenarioSetup setup, BSpline motion, const std::string& root_link,
                                     const Eigen::Isometry3d& root_pose) {
  if (setup.contacts.root().link != root_link)
    fail(s, "contacts.root", "the motion's fixed root link is '" + root_link + "' but the root surface '" +
                                 setup.contacts.root().name + "' is on '" + setup.contacts.root().link + "'");
  checkFixedIntervals(s, motion, setup.settings);
  setup.settings.interval_boundaries = s.intervals.boundaries;
  if (!s.intervals.boundaries.empty()) {  // exact end points (the file's T may differ by an ulp)
    setup.settings.interval_boundaries.front() = motion.t0();
    setup.settings.interval_boundaries.back() = motion.t1();
  }
  return ForceOptimizationInput{std::move(setup.model), root_link,      root_pose,   std::move(setup.contacts),
                                std::move(motion),      setup.settings, setup.solver};
}

ScenarioProblem buildScenarioProblem(const Scenario& s) {
  if (s.motion.source == MotionSource::Optimized)  // the motion is a result: io/trajectory_run.hpp
    throw LogicError("buildScenarioProblem: " + s.path.string() + " has motion.optimized (use solveOptimizedMotion)");
  ScenarioSetup setup = buildScenarioSetup(s);
  const Model& model = *setup.model;
  const ContactSurface& root = setup.contacts.root();
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<GeneratedMotion> generated;
  std::optional<MotionFit> csv_fit;
  double csv_time_offset = 0.0;
  JointMotion motion = [&]() -> JointMotion {
    if (s.motion.source == MotionSource::Generated) {
      const GeneratedMotionParams& p = s.motion.generated;
      MotionSpec spec;
      spec.name = s.name;
      spec.kind = underField(s, "motion.generated.kind", [&] { return motionKindFromString(p.kind); });
      spec.duration = p.duration;
      spec.com_offset = p.com_offset;
      spec.sway_frequency = p.sway_frequency;
      spec.sway_ramp = p.sway_ramp;
      spec.root_link = root.link;
      for (const auto& c : setup.contacts.surfaces())
        if (c.name != root.name) spec.held_links.push_back(c.link);
      for (const auto& [field, link] : {std::pair<const char*, std::string>{"motion.generated.wrist_link", p.wrist_link},
                                        std::pair<const char*, std::string>{"motion.generated.lifted_link", p.lifted_link}})
        if (!link.empty() && !model.hasLink(link))
          fail(s, field, "unknown link '" + link + "' (not a link of " + s.robot.urdf.string() + ")");
      for (const auto& [joint, w] : p.posture_weights)
        if (!model.hasJoint(joint))
          fail(s, "motion.generated.posture_weights." + joint, "unknown joint '" + joint + "' (not an independent joint of " +
                                                                s.robot.urdf.string() + ")");
      spec.wrist_link = p.wrist_link;
      spec.lifted_link = p.lifted_link;
      spec.foot_lift = p.foot_lift;
      spec.support_point = p.support_point ? *p.support_point : Eigen::Vector3d(root.points.rowwise().mean());
      spec.reference_posture = setup.reference_posture;
      spec.base_pose = s.robot.base_pose;
      spec.control_points = p.control_points;
      spec.degree = p.degree;
      spec.keyframe_step = p.keyframe_step;
      spec.posture_weight = p.posture_weight;
      spec.joint_posture_weights = p.posture_weights;
      spec.check_rate = std::max(1000.0, s.output.rate);
      generated = underField(s, "motion.generated", [&] { return generateMotion(model, spec); });
      return generated->motion;
    }
    const CsvMotionParams& p = s.motion.csv;
    MotionCsvLoadOptions o;
    o.read.default_posture = setup.reference_posture;
    o.spline.degree = p.degree;
    o.spline.control_points = p.control_points;
    o.spline.span_duration = p.span_duration;
    o.root_link = root.link;
    o.has_root_pose = true;  // used only when the file has no base columns
    o.root_pose = linkPoseFromUrdfRoot(model, root.link, setup.reference_posture, s.robot.base_pose);
    o.fit.joint_rad = o.fit.base_m = o.fit.base_rad = p.tolerance;
    o.fit.max_control_points = p.max_control_points;
    FittedCsvMotion fitted = underField(s, "motion.csv.file", [&] { return loadFittedMotionCsv(model, p.file.string(), o); });
    csv_fit = std::move(fitted.fit);
    csv_time_offset = fitted.time_offset;
    return std::move(fitted.motion);
  }();
  const double motion_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  checkScenarioSizes(s, motion.trajectory.t1() - motion.trajectory.t0());
  Eigen::VectorXd q_ref = setup.reference_posture;
  ForceOptimizationInput input =
      assembleInput(s, std::move(setup), motion.trajectory, motion.root_link, motion.root_pose);
  return ScenarioProblem{std::move(input),   std::move(q_ref),   std::move(generated),
                         std::move(csv_fit), csv_time_offset,    motion_time};
}

}  // namespace contacto::io
