#include "contacto/io/scenario.hpp"

#include <cmath>

#include "contacto/core/error.hpp"
#include "contacto/core/input_file.hpp"
#include "contacto/core/output_folder.hpp"
#include "contacto/io/input_limits.hpp"
#include "contacto/io/scenario_tracking.hpp"
#include "contacto/io/yaml_field.hpp"

namespace contacto::io {

namespace fs = std::filesystem;

std::optional<double> ScenarioContacts::muOf(const std::string& surface) const {
  const auto it = surface_mu.find(surface);
  if (it != surface_mu.end()) return it->second;
  return mu;
}

const std::vector<std::string>& formulationNames() {
  static const std::vector<std::string> names{"continuous-min", "continuous-critical", "sampled", "hull"};
  return names;
}

const std::vector<std::string>& motionKindNames() {
  static const std::vector<std::string> names{"lower_com", "single_support_lower_com", "sway_com"};
  return names;
}

namespace {

/// A referenced file: resolved against the scenario's folder, must exist.
fs::path existingFile(const YamlField& f, const fs::path& base_dir) {
  const fs::path p = fs::path(f.string());
  const fs::path resolved = (p.is_absolute() ? p : base_dir / p).lexically_normal();
  if (resolved.string().size() > kMaxPathLength)
    f.fail("path of " + std::to_string(resolved.string().size()) + " characters; at most " +
           std::to_string(kMaxPathLength) + " accepted");
  std::error_code ec;
  const fs::file_status st = fs::status(resolved, ec);
  if (fs::is_directory(st)) f.fail("'" + p.string() + "' is a folder, expected a file");
  if (!fs::exists(st)) f.fail("file '" + displayPath(p) + "' not found (looked for " + displayPath(resolved) + ")");
  if (!fs::is_regular_file(st)) f.fail("'" + p.string() + "' is not a regular file (a device, a pipe or a socket)");
  return resolved;
}

Eigen::Isometry3d readPose(const YamlField& f) {
  f.requireMap({"position", "orientation", "rpy"});
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const YamlField position = f.required("position");
  T.translation() = position.vector(3);
  if (!(T.translation().norm() <= kMaxBaseDistance))
    position.fail("expected a position within " + std::to_string(static_cast<int>(kMaxBaseDistance)) +
                  " m of the origin (the FED parametrization loses precision far from it)");
  const YamlField q = f.child("orientation"), rpy = f.child("rpy");
  if (q.present() && rpy.present()) rpy.fail("give either orientation (quaternion w, x, y, z) or rpy, not both");
  if (q.present()) {
    const Eigen::VectorXd v = q.vector(4);
    if (!(std::abs(v.norm() - 1.0) <= 1e-6))
      q.expected("a unit quaternion [w, x, y, z] (norm 1 within 1e-6)");
    T.linear() = Eigen::Quaterniond(v(0), v(1), v(2), v(3)).normalized().toRotationMatrix();
  } else if (rpy.present()) {
    const Eigen::VectorXd a = rpy.vector(3);  // URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)
    T.linear() = (Eigen::AngleAxisd(a(2), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a(1), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(a(0), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  return T;
}

/// A friction coefficient: > 0, and within the bounds the force layer computes with (mu^2 must not
/// overflow or underflow).
double frictionCoefficient(const YamlField& f) {
  const double mu = f.positive();
  if (!(mu >= kMinFriction && mu <= kMaxFriction)) f.expected("a friction coefficient in [1e-06, 1000]");
  return mu;
}

void readRobot(const YamlField& f, const fs::path& base, ScenarioRobot& r) {
  f.requireMap({"urdf", "posture", "base_pose"});
  r.urdf = existingFile(f.required("urdf"), base);
  r.posture = existingFile(f.required("posture"), base);
  r.base_pose = readPose(f.required("base_pose"));
}

void readContacts(const YamlField& f, const fs::path& base, ScenarioContacts& c) {
  f.requireMap({"file", "surfaces", "root", "mu", "scale"});
  c.file = existingFile(f.required("file"), base);
  if (f.child("surfaces").present()) c.surfaces = f.child("surfaces").strings(1);
  c.root = f.required("root").string();
  if (!c.surfaces.empty()) {
    bool found = false;
    for (const auto& s : c.surfaces) found = found || s == c.root;
    if (!found) f.child("root").fail("root surface '" + c.root + "' is not in contacts.surfaces");
  }
  const YamlField mu = f.required("mu");
  if (mu.node().IsMap()) {
    for (const auto& [name, value] : mu.entries()) {
      if (!c.surfaces.empty()) {
        bool used = false;
        for (const auto& s : c.surfaces) used = used || s == name;
        if (!used) value.fail("surface '" + name + "' is not in contacts.surfaces");
      }
      c.surface_mu[name] = frictionCoefficient(value);
    }
    for (const auto& s : c.surfaces)
      if (!c.surface_mu.count(s)) mu.fail("no friction coefficient for surface '" + s + "'");
  } else {
    c.mu = frictionCoefficient(mu);
  }
  c.scale = f.child("scale").present() ? f.child("scale").numberIn(kMinScale, kMaxScale) : 1.0;
}

/// motion.optimized.duration: a number (fixed T) or {initial, min, max} (T free in [min, max]).
void readOptimizedDuration(const YamlField& f, OptimizedMotionParams& p) {
  if (!f.node().IsMap()) {
    p.duration = f.positive();
    if (!(p.duration <= kMaxMotionDuration)) f.expected("a duration <= " + std::to_string(kMaxMotionDuration) + " s");
    return;
  }
  f.requireMap({"initial", "min", "max"});
  p.duration_free = true;
  p.duration_min = f.required("min").positive();
  p.duration_max = f.required("max").positive();
  p.duration = f.required("initial").positive();
  if (!(p.duration_max <= kMaxMotionDuration))
    f.child("max").expected("a duration <= " + std::to_string(kMaxMotionDuration) + " s");
  if (!(p.duration_min < p.duration_max)) f.child("max").expected("max > min (" + std::to_string(p.duration_min) + " s)");
  if (!(p.duration >= p.duration_min && p.duration <= p.duration_max))
    f.child("initial").expected("an initial duration in [min, max] = [" + std::to_string(p.duration_min) + ", " +
                                std::to_string(p.duration_max) + "] s");
}

void readMotion(const YamlField& f, const fs::path& base, ScenarioMotion& m) {
  f.requireMap({"generated", "csv", "optimized"});
  const YamlField g = f.child("generated"), csv = f.child("csv"), opt = f.child("optimized");
  if (int(g.present()) + int(csv.present()) + int(opt.present()) != 1)
    f.fail("give exactly one of motion.generated, motion.csv or motion.optimized");
  if (opt.present()) {
    m.source = MotionSource::Optimized;
    OptimizedMotionParams& p = m.optimized;
    opt.requireMap({"duration", "intervals", "degree", "initial_guess", "goals", "limits", "contact_drift", "weights",
                    "max_rounds", "reference"});
    readOptimizedDuration(opt.required("duration"), p);
    p.intervals = opt.child("intervals").integer(1, 200, p.intervals);
    p.degree = opt.child("degree").integer(3, 7, p.degree);
    if (opt.child("initial_guess").present()) p.initial_guess = opt.child("initial_guess").oneOf({"posture", "reference"});
    if (const YamlField goals = opt.child("goals"); goals.present()) {
      goals.requireMap({"com_offset", "com_tolerance", "poses"});
      if (goals.child("poses").present()) {
        if (p.duration_free)
          goals.child("poses").fail("pose goals need a fixed motion.optimized.duration (their times are in seconds)");
        p.pose_goals = readPoseGoals(goals.child("poses"), p.duration);
      }
      if (goals.child("com_offset").present()) p.com_offset = Eigen::Vector3d(goals.child("com_offset").vector(3));
      p.com_tolerance = goals.child("com_tolerance").positive(p.com_tolerance);
    }
    if (const YamlField l = opt.child("limits"); l.present()) {
      l.requireMap({"positions", "velocities", "torques", "velocity_scale", "torque_scale", "method"});
      if (l.child("method").present()) p.limit_method = l.child("method").oneOf({"exact", "hull"});
      p.position_limits = l.child("positions").boolean(p.position_limits);
      p.velocity_limits = l.child("velocities").boolean(p.velocity_limits);
      p.torque_limits = l.child("torques").boolean(p.torque_limits);
      p.velocity_scale = l.child("velocity_scale").positive(p.velocity_scale);
      p.torque_scale = l.child("torque_scale").positive(p.torque_scale);
    }
    p.contact_drift = opt.child("contact_drift").positive(p.contact_drift);
    if (const YamlField w = opt.child("weights"); w.present()) {
      w.requireMap({"force", "torque", "jerk", "reference", "duration"});
      if (w.child("duration").present()) {
        p.weight_duration = w.child("duration").nonNegative(0.0);
        if (!p.duration_free)
          w.child("duration").fail("a duration weight needs a free duration: give motion.optimized.duration as "
                                   "{initial: T0, min: T_min, max: T_max}");
      }
      p.weight_reference = w.child("reference").nonNegative(p.weight_reference);
      p.weight_force = w.child("force").nonNegative(p.weight_force);
      p.weight_torque = w.child("torque").nonNegative(p.weight_torque);
      p.weight_jerk = w.child("jerk").nonNegative(p.weight_jerk);
    }
    p.max_rounds = opt.child("max_rounds").integer(1, 1000, p.max_rounds);
    if (const YamlField r = opt.child("reference"); r.present()) {  // io/scenario_tracking.hpp
      if (r.node().IsScalar()) {
        p.reference = r.oneOf({"posture"});
      } else {
        auto motion = std::make_shared<ScenarioMotion>();
        readMotion(r, base, *motion);
        if (motion->source == MotionSource::Optimized) r.fail("expected generated or csv (a given motion), not optimized");
        p.reference = "motion";
        p.reference_motion = std::move(motion);
      }
    }
    checkReferenceWeight(opt, p);
    if (p.initial_guess == "reference" && p.reference != "motion")
      opt.child("initial_guess").fail("initial_guess: reference needs a reference motion (motion.optimized.reference: {generated: ...} or {csv: ...})");
  } else if (g.present()) {
    m.source = MotionSource::Generated;
    GeneratedMotionParams& p = m.generated;
    g.requireMap({"kind", "duration", "com_offset", "sway_frequency", "sway_ramp", "wrist_link", "lifted_link",
                  "foot_lift", "support_point", "control_points", "degree", "keyframe_step", "posture_weight",
                  "posture_weights"});
    p.kind = g.required("kind").oneOf({"lower_com", "single_support_lower_com", "sway_com"});
    p.duration = g.required("duration").positive();
    if (!(p.duration <= kMaxMotionDuration))
      g.child("duration").expected("a duration <= " + std::to_string(static_cast<int>(kMaxMotionDuration)) + " s");
    p.com_offset = g.child("com_offset").number(p.com_offset);
    p.sway_frequency = g.child("sway_frequency").positive(p.sway_frequency);
    p.sway_ramp = g.child("sway_ramp").positive(p.sway_ramp);
    if (p.kind == "sway_com" && !(p.sway_ramp <= p.duration / 2))
      g.child("sway_ramp").fail("expected a ramp <= duration / 2 (" + std::to_string(p.duration / 2) + " s)");
    p.wrist_link = g.child("wrist_link").string("");
    p.lifted_link = g.child("lifted_link").string("");
    if (p.kind == "single_support_lower_com" && p.lifted_link.empty())
      g.required("lifted_link").string();
    p.foot_lift = g.child("foot_lift").nonNegative(p.foot_lift);
    if (g.child("support_point").present()) p.support_point = Eigen::Vector3d(g.child("support_point").vector(3));
    p.degree = g.child("degree").integer(3, 9, p.degree);
    p.control_points = g.child("control_points").integer(p.degree + 1, kMaxMotionControlPoints, p.control_points);
    p.keyframe_step = g.child("keyframe_step").positive(p.keyframe_step);
    if (!(p.keyframe_step <= p.duration / 4))
      g.child("keyframe_step").fail("expected a step <= duration / 4");
    if (!(p.duration / p.keyframe_step <= kMaxKeyframes))
      g.child("keyframe_step").fail("expected a step >= duration / " + std::to_string(kMaxKeyframes) + " = " +
                                    std::to_string(p.duration / kMaxKeyframes) + " s (at most " +
                                    std::to_string(kMaxKeyframes) + " IK keyframes)");
    p.posture_weight = g.child("posture_weight").nonNegative(p.posture_weight);
    if (const YamlField w = g.child("posture_weights"); w.present())
      for (const auto& [joint, value] : w.entries()) p.posture_weights.emplace_back(joint, value.nonNegative());
  } else {
    m.source = MotionSource::Csv;
    CsvMotionParams& p = m.csv;
    csv.requireMap({"file", "degree", "control_points", "span_duration", "tolerance", "max_control_points"});
    p.file = existingFile(csv.required("file"), base);
    p.degree = csv.child("degree").integer(3, 9, p.degree);
    p.control_points = csv.child("control_points").integer(0, kMaxMotionControlPoints, p.control_points);
    if (p.control_points != 0 && p.control_points < p.degree + 1)
      csv.child("control_points").expected("0 (automatic) or an integer >= degree + 1 = " + std::to_string(p.degree + 1));
    p.span_duration = csv.child("span_duration").positive(p.span_duration);
    if (!(p.span_duration >= kMaxMotionDuration / kMaxMotionControlPoints))
      csv.child("span_duration").expected("a span >= " + std::to_string(kMaxMotionDuration / kMaxMotionControlPoints) + " s");
    p.tolerance = csv.child("tolerance").positive(p.tolerance);
    if (!(p.tolerance <= 1.0)) csv.child("tolerance").expected("a tolerance in (0, 1] (rad and m)");
    p.max_control_points = csv.child("max_control_points").integer(p.degree + 1, kMaxMotionControlPoints, p.max_control_points);
  }
}

/// Sizes that follow from the motion's duration: interval count, output samples.
void checkSizes(const YamlField& root, const Scenario& s, double duration) {
  const YamlField intervals = root.child("intervals").child("max_length");
  if (s.intervals.boundaries.empty() && !(duration / s.intervals.max_length <= kMaxIntervals))
    intervals.fail("expected a length >= duration / " + std::to_string(kMaxIntervals) + " = " +
                   std::to_string(duration / kMaxIntervals) + " s (at most " + std::to_string(kMaxIntervals) +
                   " constraint intervals), got " + std::to_string(s.intervals.max_length));
  if (!(s.output.rate * duration <= kMaxOutputSamples))
    root.child("output").child("rate").fail("rate x duration = " + std::to_string(s.output.rate * duration) +
                                            " output samples; at most " +
                                            std::to_string(static_cast<long long>(kMaxOutputSamples)) + " accepted");
}

}  // namespace

Scenario parseScenario(const std::string& yaml, const std::string& file, const fs::path& base_dir) {
  const YamlField root = YamlField::parse(yaml, file);
  if (!root.node().IsMap()) root.expected("a map (robot, contacts, motion, ...)");
  root.requireMap({"name", "description", "robot", "contacts", "motion", "forces", "constraints", "intervals",
                   "solver", "output", "certify"});
  Scenario s;
  s.path = fs::absolute(fs::path(file)).lexically_normal();
  s.name = root.child("name").string(fs::path(file).stem().string());
  s.description = root.child("description").present() ? root.child("description").string() : "";
  const fs::path base = fs::absolute(base_dir).lexically_normal();
  readRobot(root.required("robot"), base, s.robot);
  readContacts(root.required("contacts"), base, s.contacts);
  readMotion(root.required("motion"), base, s.motion);

  if (const YamlField f = root.child("forces"); f.present()) {
    f.requireMap({"degree", "control_points", "regularization"});
    s.forces.degree = f.child("degree").integer(1, 7, s.forces.degree);
    s.forces.control_points =
        f.child("control_points").integer(s.forces.degree + 1, kMaxForceControlPoints, s.forces.control_points);
    s.forces.regularization = f.child("regularization").nonNegative(s.forces.regularization);
  }
  if (const YamlField f = root.child("constraints"); f.present()) {
    f.requireMap({"formulation", "samples_per_interval", "friction", "taylor_order", "strategy", "margin"});
    if (f.child("formulation").present())
      s.constraints.formulation =
          f.child("formulation").oneOf({"continuous-min", "continuous-critical", "sampled", "hull"});
    s.constraints.samples_per_interval = f.child("samples_per_interval").integer(1, kMaxSamplesPerInterval, 1);
    if (f.child("friction").present()) s.constraints.friction = f.child("friction").oneOf({"cone", "pyramid"});
    s.constraints.taylor_order = f.child("taylor_order").integer(3, 7, s.constraints.taylor_order);
    if (f.child("strategy").present()) s.constraints.strategy = f.child("strategy").oneOf({"exchange", "direct"});
    s.constraints.margin = f.child("margin").nonNegative(s.constraints.margin);
  }
  if (const YamlField f = root.child("intervals"); f.present()) {
    f.requireMap({"max_length", "boundaries"});
    s.intervals.max_length = f.child("max_length").positive(s.intervals.max_length);
    if (const YamlField b = f.child("boundaries"); b.present()) {
      const auto items = b.items(2);
      if (items.size() > static_cast<std::size_t>(kMaxIntervals) + 1)
        b.expected("at most " + std::to_string(kMaxIntervals + 1) + " boundaries");
      for (std::size_t i = 0; i < items.size(); ++i) {
        const double t = items[i].number();
        if (i == 0 && t != 0.0) items[i].expected("0 (intervals start at t = 0)");
        if (i > 0 && !(t > s.intervals.boundaries.back()))
          items[i].expected("a time > the previous boundary " + std::to_string(s.intervals.boundaries.back()));
        s.intervals.boundaries.push_back(t);
      }
    }
  }
  if (const YamlField f = root.child("solver"); f.present()) {
    f.requireMap({"tolerance", "acceptable_tolerance", "max_iterations", "time_limit", "print_level", "hessian"});
    s.solver.tolerance = f.child("tolerance").positive(s.solver.tolerance);
    s.solver.acceptable_tolerance = f.child("acceptable_tolerance").positive(s.solver.acceptable_tolerance);
    s.solver.max_iterations = f.child("max_iterations").integer(0, 1000000, s.solver.max_iterations);
    s.solver.time_limit = f.child("time_limit").positive(s.solver.time_limit);
    if (!(s.solver.time_limit <= kMaxSolverTime)) f.child("time_limit").expected("a limit <= 1e6 s");
    s.solver.print_level = f.child("print_level").integer(0, 12, s.solver.print_level);
    if (f.child("hessian").present()) s.solver.hessian = f.child("hessian").oneOf({"exact", "limited-memory"});
  }
  if (const YamlField f = root.child("output"); f.present()) {
    f.requireMap({"rate", "figures"});
    s.output.rate = f.child("rate").positive(s.output.rate);
    if (!(s.output.rate <= kMaxRate)) f.child("rate").expected("a rate <= 100000 Hz");
    s.output.figures = f.child("figures").boolean(s.output.figures);
  }
  if (const YamlField f = root.child("certify"); f.present()) {
    if (f.node().IsScalar()) {
      s.certify.enabled = f.boolean(false);
    } else {
      f.requireMap({"enabled", "order", "max_depth", "fed_relative"});
      s.certify.enabled = f.child("enabled").boolean(true);
      s.certify.order = f.child("order").integer(3, 7, s.certify.order);
      s.certify.max_depth = f.child("max_depth").integer(0, 20, s.certify.max_depth);
      s.certify.fed_relative = f.child("fed_relative").positive(s.certify.fed_relative);
    }
  }
  if (s.motion.source == MotionSource::Generated) checkSizes(root, s, s.motion.generated.duration);
  if (s.motion.source == MotionSource::Generated && !s.intervals.boundaries.empty() &&
      std::abs(s.intervals.boundaries.back() - s.motion.generated.duration) > 1e-12)
    root.child("intervals").child("boundaries").fail("the last boundary must be the motion's duration " +
                                                      std::to_string(s.motion.generated.duration) + " s");
  return s;
}

Scenario loadScenario(const fs::path& path) {
  const std::string text = readInputFile(path.string(), "scenario file", kMaxYamlBytes);
  return parseScenario(text, path.string(), path.has_parent_path() ? path.parent_path() : fs::path("."));
}

void checkScenarioSizes(const Scenario& s, double duration) {
  const YamlField root(YAML::Node(), s.path.string(), "");
  checkSizes(root, s, duration);
}

}  // namespace contacto::io
