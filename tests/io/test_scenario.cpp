// Scenario files: every shipped example loads; every kind of bad input is an InputError naming
// the file, the field path and what was expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "contacto/io/trajectory_run.hpp"
#include "io_test_paths.hpp"

namespace {

namespace fs = std::filesystem;
using contacto::InputError;
using contacto::io::loadScenario;
using contacto::io::parseScenario;
using contacto::io::Scenario;
using contacto::testing::examplesDir;
using contacto::testing::readText;

std::string flagshipText() { return readText(examplesDir() / "hrp2_double_support.yaml"); }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not in the flagship scenario";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// Parses `text` as if it were examples/bad.yaml and returns the InputError message ("" if none).
std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "examples/bad.yaml", examplesDir());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expectError(const std::string& text, const std::vector<std::string>& fragments) {
  const std::string msg = errorOf(text);
  ASSERT_FALSE(msg.empty()) << "expected an InputError";
  EXPECT_EQ(msg.rfind("examples/bad.yaml", 0), 0u) << msg;  // starts with the file name
  for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
}

TEST(Scenario, EveryShippedExampleLoads) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(examplesDir())) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = loadScenario(entry.path());
    ++count;
    EXPECT_EQ(s.name, entry.path().stem().string());  // names match files (outputs are named after them)
    EXPECT_TRUE(fs::is_regular_file(s.robot.urdf));
    EXPECT_TRUE(fs::is_regular_file(s.robot.posture));
    EXPECT_TRUE(fs::is_regular_file(s.contacts.file));
    EXPECT_FALSE(s.contacts.root.empty());
    EXPECT_GT(s.contacts.muOf(s.contacts.root).value_or(0.0), 0.0);
    EXPECT_NEAR(s.robot.base_pose.linear().determinant(), 1.0, 1e-12);
  }
  EXPECT_GE(count, 7);
}

TEST(Scenario, OptimizedMotionValuesAndErrors) {
  const Scenario s = loadScenario(examplesDir() / "hrp2_squat_trajopt.yaml");
  ASSERT_EQ(s.motion.source, contacto::io::MotionSource::Optimized);
  const contacto::io::OptimizedMotionParams& p = s.motion.optimized;
  EXPECT_EQ(p.duration, 2.2);
  EXPECT_EQ(p.intervals, 11);
  EXPECT_EQ(p.com_offset, Eigen::Vector3d(0.0, 0.0, -0.10));
  EXPECT_EQ(p.contact_drift, 1e-4);
  EXPECT_TRUE(p.position_limits && p.velocity_limits && p.torque_limits);
  const std::string text = readText(examplesDir() / "hrp2_squat_trajopt.yaml");
  auto in = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  expectError(in("intervals: 11", "intervals: 0"), {"motion.optimized.intervals"});
  expectError(in("contact_drift: 1.0e-4", "contact_drift: -1"), {"motion.optimized.contact_drift", "> 0"});
  expectError(in("initial_guess: posture", "initial_guess: csv"), {"motion.optimized.initial_guess"});
  expectError(in("com_offset: [0.0, 0.0, -0.10]", "com_offset: [0.0, -0.10]"), {"motion.optimized.goals.com_offset"});
  expectError(in("  optimized:", "  csv: {file: x.csv}\n  optimized:"), {"exactly one of"});
  EXPECT_EQ(p.limit_method, "exact");  // default
  EXPECT_FALSE(p.duration_free);
  // A free duration: {initial, min, max} and the weight on T; bad bounds name the field.
  const Scenario fast = loadScenario(examplesDir() / "hrp2_fast_squat_trajopt.yaml");
  const contacto::io::OptimizedMotionParams& f = fast.motion.optimized;
  EXPECT_TRUE(f.duration_free);
  EXPECT_EQ(f.duration, 2.2);
  EXPECT_EQ(f.duration_min, 0.2);
  EXPECT_EQ(f.duration_max, 3.0);
  EXPECT_EQ(f.weight_duration, 100.0);
  const contacto::TrajectorySettings fs_ = contacto::io::trajectorySettings(fast);
  EXPECT_TRUE(fs_.duration_free);
  EXPECT_EQ(fs_.duration_min, 0.2);
  EXPECT_EQ(fs_.weight_duration, 100.0);
  expectError(in("duration: 2.2", "duration: {initial: 2.2, min: 3.0, max: 4.0}"),
              {"motion.optimized.duration.initial", "[min, max]"});
  expectError(in("duration: 2.2", "duration: {initial: 2.2, min: 3.0, max: 1.0}"), {"motion.optimized.duration.max", "max > min"});
  expectError(in("duration: 2.2", "duration: {initial: 2.2, min: 0.5}"), {"motion.optimized.duration.max"});
  expectError(in("duration: 2.2", "duration: {initial: 2.2, min: -1, max: 3}"), {"motion.optimized.duration.min"});
  expectError(in("duration: 2.2", "duration: {initial: 2.2, min: 0.5, max: 3, step: 1}"), {"motion.optimized.duration", "step"});
  expectError(in("jerk: 1.0e-4}", "jerk: 1.0e-4, duration: 1.0}"), {"motion.optimized.weights.duration", "free duration"});
  const Scenario freeT = parseScenario(in("duration: 2.2", "duration: {initial: 2.2, min: 0.5, max: 3.0}"),
                                       "examples/free.yaml", examplesDir());
  EXPECT_TRUE(freeT.motion.optimized.duration_free);
  EXPECT_EQ(freeT.motion.optimized.weight_duration, 0.0);
  // The sampled / hull rows carry their T column (trajectory_formulation.hpp): a free duration with
  // them is accepted and reaches the settings.
  for (const char* formulation : {"sampled", "hull"}) {
    std::string t = in("duration: 2.2", "duration: {initial: 2.2, min: 0.5, max: 3.0}");
    t.replace(t.find("friction: cone"), 14, std::string("friction: cone\n  formulation: ") + formulation);
    const contacto::TrajectorySettings ts =
        contacto::io::trajectorySettings(parseScenario(t, "examples/fixed_rows_free.yaml", examplesDir()));
    EXPECT_TRUE(ts.duration_free) << formulation;
    EXPECT_EQ(ts.formulation, std::string(formulation) == "sampled" ? contacto::ConstraintFormulation::Sampled
                                                                    : contacto::ConstraintFormulation::Hull);
  }
  expectError(in("torques: true}", "torques: true, method: taylor}"), {"motion.optimized.limits.method", "exact", "hull"});
  const Scenario hull = parseScenario(in("torques: true}", "torques: true, method: hull}"), "examples/hull.yaml", examplesDir());
  EXPECT_EQ(hull.motion.optimized.limit_method, "hull");
  EXPECT_EQ(contacto::io::trajectorySettings(hull).limit_method, contacto::TrajectoryLimitMethod::ConvexHull);
  EXPECT_EQ(contacto::io::trajectorySettings(s).limit_method, contacto::TrajectoryLimitMethod::Exact);
  // constraints.formulation continuous-critical: the exchange adds every violated critical point.
  EXPECT_EQ(contacto::io::trajectorySettings(s).exchange.rule, contacto::sip::ExchangeRule::WorstPoint);
  const Scenario critical =
      parseScenario(in("friction: cone", "friction: cone\n  formulation: continuous-critical"), "examples/c.yaml", examplesDir());
  EXPECT_EQ(contacto::io::trajectorySettings(critical).exchange.rule, contacto::sip::ExchangeRule::EveryCriticalPoint);
}

TEST(Scenario, FlagshipValuesAndDefaults) {
  const Scenario s = loadScenario(examplesDir() / "hrp2_double_support.yaml");
  EXPECT_EQ(s.contacts.surfaces, (std::vector<std::string>{"RightFoot", "LeftFoot"}));
  EXPECT_EQ(s.contacts.root, "RightFoot");
  EXPECT_DOUBLE_EQ(*s.contacts.mu, 0.7);
  EXPECT_EQ(s.motion.source, contacto::io::MotionSource::Generated);
  EXPECT_EQ(s.motion.generated.kind, "lower_com");
  EXPECT_DOUBLE_EQ(s.motion.generated.duration, 2.2);
  EXPECT_DOUBLE_EQ(s.robot.base_pose.translation().z(), 0.648702);
  EXPECT_EQ(s.forces.control_points, 20);
  EXPECT_EQ(s.constraints.formulation, "continuous-min");
  EXPECT_EQ(s.constraints.taylor_order, 5);
  EXPECT_DOUBLE_EQ(s.output.rate, 1000.0);  // default
  EXPECT_TRUE(s.output.figures);            // default
  // Relative paths are resolved against the scenario's folder.
  EXPECT_EQ(s.robot.urdf, (examplesDir() / "../data/robots/hrp2/hrp2.urdf").lexically_normal());
}

TEST(Scenario, MinimalScenarioTakesDocumentedDefaults) {
  const std::string text =
      "robot: {urdf: ../data/robots/hrp2/hrp2.urdf, posture: ../data/robots/hrp2/halfsitting.yaml,\n"
      "        base_pose: {position: [0, 0, 0.648702]}}\n"
      "contacts: {file: ../data/robots/hrp2/contacts.yaml, root: RightFoot, mu: 0.5}\n"
      "motion: {generated: {kind: lower_com, duration: 2.0}}\n";
  const Scenario s = parseScenario(text, "examples/minimal.yaml", examplesDir());
  EXPECT_EQ(s.name, "minimal");
  EXPECT_TRUE(s.contacts.surfaces.empty());  // all of the file
  EXPECT_TRUE(s.robot.base_pose.linear().isIdentity(0.0));
  EXPECT_EQ(s.forces.degree, 3);
  EXPECT_EQ(s.forces.control_points, 20);
  EXPECT_EQ(s.constraints.friction, "cone");
  EXPECT_DOUBLE_EQ(s.intervals.max_length, 0.2);
  EXPECT_TRUE(s.intervals.boundaries.empty());
  EXPECT_EQ(s.solver.hessian, "exact");
  EXPECT_DOUBLE_EQ(s.solver.tolerance, 1e-8);
}

TEST(Scenario, NegativeOrZeroMuNamesTheField) {
  expectError(replaced(flagshipText(), "mu: 0.7", "mu: -0.3"), {"contacts.mu: expected a number > 0, got -0.3"});
  expectError(replaced(flagshipText(), "mu: 0.7", "mu: 0"), {"contacts.mu: expected a number > 0, got 0"});
  expectError(replaced(flagshipText(), "mu: 0.7", "mu: {RightFoot: 0.7, LeftFoot: -1}"),
              {"contacts.mu.LeftFoot: expected a number > 0, got -1"});
  expectError(replaced(flagshipText(), "mu: 0.7", "mu: {RightFoot: 0.7}"),
              {"contacts.mu", "no friction coefficient for surface 'LeftFoot'"});
  expectError(replaced(flagshipText(), "mu: 0.7", "mu: .nan"), {"contacts.mu: expected a finite number"});
}

TEST(Scenario, PerSurfaceMu) {
  const Scenario s = parseScenario(replaced(flagshipText(), "mu: 0.7", "mu: {RightFoot: 0.6, LeftFoot: 0.4}"),
                                   "examples/x.yaml", examplesDir());
  EXPECT_DOUBLE_EQ(*s.contacts.muOf("RightFoot"), 0.6);
  EXPECT_DOUBLE_EQ(*s.contacts.muOf("LeftFoot"), 0.4);
}

TEST(Scenario, UnknownKeysAreErrors) {
  expectError(replaced(flagshipText(), "contacts:", "contact:"), {"contact: unknown field", "allowed here"});
  expectError(replaced(flagshipText(), "max_iterations: 500", "max_iteration: 500"),
              {"solver.max_iteration: unknown field", "max_iterations"});
  expectError(replaced(flagshipText(), "com_offset: -0.10", "com_ofset: -0.10"),
              {"motion.generated.com_ofset: unknown field"});
  expectError(replaced(flagshipText(), "  root: RightFoot", "  root: RightFoot\n  root: LeftFoot"),
              {"contacts.root: duplicate field"});
}

TEST(Scenario, WrongTypesAndRanges) {
  expectError(replaced(flagshipText(), "duration: 2.2", "duration: fast"),
              {"motion.generated.duration: expected a number, got fast"});
  expectError(replaced(flagshipText(), "duration: 2.2", "duration: [2.2]"),
              {"motion.generated.duration: expected a number, got a list"});
  expectError(replaced(flagshipText(), "taylor_order: 5", "taylor_order: 9"),
              {"constraints.taylor_order: expected an integer in [3, 7], got 9"});
  expectError(replaced(flagshipText(), "taylor_order: 5", "taylor_order: 5\n  strategy: fast"),
              {"constraints.strategy", "exchange", "direct"});
  expectError(replaced(flagshipText(), "taylor_order: 5", "taylor_order: 5\n  margin: -0.001"),
              {"constraints.margin"});
  {
    const Scenario s = parseScenario(replaced(flagshipText(), "taylor_order: 5", "taylor_order: 5\n  strategy: direct\n  margin: 0"),
                                     "examples/x.yaml", examplesDir());
    EXPECT_EQ(s.constraints.strategy, "direct");
    EXPECT_EQ(s.constraints.margin, 0.0);
  }
  expectError(replaced(flagshipText(), "control_points: 20", "control_points: 2.5"),
              {"forces.control_points: expected an integer"});
  expectError(replaced(flagshipText(), "formulation: continuous-min", "formulation: continuous"),
              {"constraints.formulation: expected one of continuous-min, continuous-critical, sampled, hull, got "
               "continuous"});
  expectError(replaced(flagshipText(), "friction: cone", "friction: square"), {"constraints.friction"});
  expectError(replaced(flagshipText(), "hessian: exact", "hessian: bfgs"), {"solver.hessian", "limited-memory"});
  expectError(replaced(flagshipText(), "position: [0.0, 0.0, 0.648702]", "position: [0.0, 0.648702]"),
              {"robot.base_pose.position: expected a list of 3 numbers"});
  expectError(replaced(flagshipText(), "orientation: [1.0, 0.0, 0.0, 0.0]", "orientation: [1.0, 0.0, 1.0, 0.0]"),
              {"robot.base_pose.orientation: expected a unit quaternion"});
  expectError(replaced(flagshipText(), "surfaces: [RightFoot, LeftFoot]", "surfaces: RightFoot"),
              {"contacts.surfaces: expected a list"});
  expectError(replaced(flagshipText(), "rate: 1000", "rate: -5"), {"output.rate: expected a number > 0"});
  expectError(replaced(flagshipText(), "kind: lower_com", "kind: jump"), {"motion.generated.kind: expected one of"});
  expectError(replaced(flagshipText(), "CHEST_JOINT0: 20", "CHEST_JOINT0: heavy"),
              {"motion.generated.posture_weights.CHEST_JOINT0: expected a number, got heavy"});
  expectError(replaced(flagshipText(), "CHEST_JOINT0: 20", "CHEST_JOINT0: -1"),
              {"motion.generated.posture_weights.CHEST_JOINT0: expected a number >= 0, got -1"});
}

TEST(Scenario, MissingFieldsAndFiles) {
  expectError(replaced(flagshipText(), "  root: RightFoot ", "  #root: RightFoot "),
              {"contacts.root: required field is missing"});
  expectError(replaced(flagshipText(), "hrp2/hrp2.urdf", "hrp2/hrp3.urdf"),
              {"robot.urdf: file '../data/robots/hrp2/hrp3.urdf' not found"});
  expectError(replaced(flagshipText(), "root: RightFoot", "root: LeftHand"),
              {"contacts.root: root surface 'LeftHand' is not in contacts.surfaces"});
  expectError(replaced(flagshipText(), "motion:\n", "motion:\n  csv: {file: nothing.csv}\n"),
              {"motion: give exactly one of motion.generated, motion.csv or motion.optimized"});
  EXPECT_THROW(loadScenario(examplesDir() / "does_not_exist.yaml"), InputError);
}

TEST(Scenario, MalformedYamlGivesTheLine) {
  const std::string msg = errorOf(replaced(flagshipText(), "  mu: 0.7", "  mu: [0.7"));
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
  EXPECT_NE(msg.find("examples/bad.yaml:"), std::string::npos) << msg;
  expectError("just a string", {"expected a map"});
  expectError("", {"expected a map"});
}

TEST(Scenario, FixedIntervalBoundaries) {
  const std::string ok = replaced(flagshipText(), "  max_length: 0.2",
                                  "  max_length: 0.2\n  boundaries: [0, 0.4, 0.8, 1.2, 1.6, 2.0, 2.2]");
  const Scenario s = parseScenario(ok, "examples/x.yaml", examplesDir());
  EXPECT_EQ(s.intervals.boundaries.size(), 7u);
  expectError(replaced(flagshipText(), "  max_length: 0.2", "  boundaries: [0, 0.4, 0.3, 2.2]"),
              {"intervals.boundaries[2]: expected a time > the previous boundary"});
  expectError(replaced(flagshipText(), "  max_length: 0.2", "  boundaries: [0.1, 0.4, 2.2]"),
              {"intervals.boundaries[0]: expected 0"});
  expectError(replaced(flagshipText(), "  max_length: 0.2", "  boundaries: [0, 0.4, 2.0]"),
              {"intervals.boundaries", "must be the motion's duration"});
}

}  // namespace

namespace {
std::string csvText() { return readText(examplesDir() / "hrp2_double_support_csv.yaml"); }
}  // namespace

// motion.csv.tolerance / max_control_points (issue 10 §3): parsed, defaulted, range-checked; the
// shipped CSV scenario's motion reproduces its samples within the tolerance and says so.
TEST(Scenario, CsvFitToleranceFieldsAndTheShippedCsvFit) {
  const Scenario d = parseScenario(csvText(), "examples/x.yaml", examplesDir());
  EXPECT_EQ(d.motion.csv.tolerance, 1e-4);
  EXPECT_EQ(d.motion.csv.max_control_points, 2000);
  const std::string with = replaced(csvText(), "control_points: 22", "control_points: 22\n    tolerance: 1.0e-5\n    max_control_points: 300");
  const Scenario s = parseScenario(with, "examples/x.yaml", examplesDir());
  EXPECT_EQ(s.motion.csv.tolerance, 1e-5);
  EXPECT_EQ(s.motion.csv.max_control_points, 300);
  expectError(replaced(csvText(), "control_points: 22", "control_points: 22\n    tolerance: 0"),
              {"motion.csv.tolerance: expected a number > 0"});
  expectError(replaced(csvText(), "control_points: 22", "control_points: 22\n    tolerance: 5"), {"motion.csv.tolerance"});
  expectError(replaced(csvText(), "control_points: 22", "control_points: 22\n    max_control_points: 3"),
              {"motion.csv.max_control_points: expected an integer in [6,"});
  // The fit of the shipped CSV (10 ms samples of the generated motion): within the tolerance.
  const contacto::io::ScenarioProblem p = contacto::io::buildScenarioProblem(d);
  ASSERT_TRUE(p.csv_fit.has_value());
  EXPECT_LE(p.csv_fit->error.max_joint_rad, 1e-4);
  EXPECT_LE(p.csv_fit->error.max_base_m, 1e-4);
  EXPECT_LE(p.csv_fit->error.max_base_rad, 1e-4);
  EXPECT_FALSE(p.csv_fit->error.joint.empty());
  const nlohmann::json j = contacto::io::fitErrorJson(*p.csv_fit, p.csv_time_offset);
  for (const char* key : {"max_joint_rad", "joint", "max_base_m", "max_base_rad", "control_points", "initial"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["max_joint_rad"].get<double>(), p.csv_fit->error.max_joint_rad);
  // A generated motion has no fit error.
  EXPECT_FALSE(contacto::io::buildScenarioProblem(loadScenario(examplesDir() / "hrp2_double_support.yaml")).csv_fit);
}
