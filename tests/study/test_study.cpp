// The study's claims on the shipped scenarios (examples/*.yaml), and its helpers against
// independent references (closed-form line fits, hand-made tables, the forces layer's intervals).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "contacto/core/error.hpp"
#include "contacto/forces/intervals.hpp"
#include "contacto/study/formulation_comparison.hpp"
#include "contacto/study/frontier.hpp"
#include "contacto/study/scaling.hpp"
#include "contacto/study/scenario_input.hpp"
#include "contacto/study/study_tables.hpp"
#include "testing/data.hpp"

namespace contacto::study {
namespace {

namespace fs = std::filesystem;

std::string scenarioFile(const std::string& name) { return testing::dataDir() + "/../examples/" + name + ".yaml"; }

/// Scenarios are expensive to build (the motion generator runs IK): one per test program.
const StudyProblem& shipped(const std::string& name) {
  static std::map<std::string, StudyProblem> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, loadStudyProblem(scenarioFile(name))).first;
  return it->second;
}

FormulationCase caseNamed(const std::string& label) { return selectCases(label).at(0); }

TEST(StudyCases, SelectsByLabelAndRejectsUnknownNames) {
  EXPECT_EQ(selectCases("").size(), 5u);
  const auto two = selectCases("hull,sampled-x4");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].formulation, ConstraintFormulation::Hull);
  EXPECT_EQ(two[1].formulation, ConstraintFormulation::Sampled);
  EXPECT_EQ(two[1].samples_per_interval, 4);
  try {
    selectCases("continuous-min,hul");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hul"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--formulations"), std::string::npos);
  }
}

TEST(StudyFit, RecoversAnExactLineAndRejectsDegenerateData) {
  const LinearFit f = fitLine({5, 10, 20, 40, 80}, {1.5 + 0.02 * 5, 1.5 + 0.02 * 10, 1.5 + 0.02 * 20,
                                                     1.5 + 0.02 * 40, 1.5 + 0.02 * 80});
  EXPECT_NEAR(f.slope, 0.02, 1e-12);
  EXPECT_NEAR(f.intercept, 1.5, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  // y = x^2 on 0..3: closed-form least squares slope 3, intercept -1.
  const LinearFit q = fitLine({0, 1, 2, 3}, {0, 1, 4, 9});
  EXPECT_NEAR(q.slope, 3.0, 1e-12);
  EXPECT_NEAR(q.intercept, -1.0, 1e-12);
  EXPECT_THROW(fitLine({1, 1}, {2, 3}), NumericError);
  EXPECT_THROW(fitLine({1}, {2}), InputError);
}

TEST(StudyDenseTimes, CoverTheRangeAtTheRate) {
  const auto t = denseTimes(0.0, 2.2, 1000.0);
  ASSERT_EQ(t.size(), 2201u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 2.2);
  EXPECT_NEAR(t[1] - t[0], 1e-3, 1e-12);
  EXPECT_THROW(denseTimes(1.0, 1.0, 1000.0), InputError);
  EXPECT_THROW(denseTimes(0.0, 1.0, 0.0), InputError);
}

// Tables written from a hand-made comparison: the files exist, parse, and carry the values.
TEST(StudyOutputs, ComparisonFilesParseAndCarryTheValues) {
  Comparison cmp;
  cmp.scenario = "hand_made";
  cmp.mu = 0.7;
  cmp.contact_points = 8;
  CaseOutcome a;
  a.formulation = caseNamed("continuous-min");
  a.status = SolverStatus::Solved;
  a.iterations = 12;
  a.dense.min_cone_margin = 3.5;
  a.dense.min_normal_force = 10.0;
  a.violation_between_samples = NAN;
  CaseOutcome b = a;
  b.formulation = caseNamed("sampled-x1");
  b.dense.min_cone_margin = -0.25;
  b.violation_between_samples = 0.25;
  cmp.rows = {a, b};
  const fs::path dir = fs::temp_directory_path() / ("contacto_study_cmp_" + std::to_string(::getpid()));
  writeComparison(cmp, dir);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "compare.json"));
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_EQ(j["rows"][0]["formulation"], "continuous-min");
  EXPECT_TRUE(j["rows"][0]["densely_feasible"].get<bool>());
  EXPECT_TRUE(j["rows"][0]["violation_between_samples"].is_null());
  EXPECT_FALSE(j["rows"][1]["densely_feasible"].get<bool>());
  EXPECT_DOUBLE_EQ(j["rows"][1]["violation_between_samples"].get<double>(), 0.25);
  std::ifstream csv(dir / "compare.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 3);
  std::ifstream md(dir / "compare.md");
  std::stringstream mds;
  mds << md.rdbuf();
  EXPECT_NE(mds.str().find("| sampled-x1 | solved |"), std::string::npos);
  fs::remove_all(dir);
}

// The uniform-interval construction gives exactly N intervals (counted by the forces layer's own
// interval builder) and a refitted motion close to the original.
TEST(StudyScaling, UniformIntervalsGiveTheRequestedCount) {
  const StudyProblem& p = shipped("hrp2_double_support");
  for (int n : {5, 20, 40}) {
    const ForceOptimizationInput in = withUniformIntervals(p.input, 5, n);
    const BSpline force_knots(in.settings.force_degree,
                              BSpline::clampedUniformKnots(in.settings.force_degree, in.settings.force_control_points,
                                                           in.motion.t0(), in.motion.t1()),
                              Eigen::MatrixXd::Zero(1, in.settings.force_control_points));
    const auto intervals = subdivideIntervals(
        mergeBreakpoints({in.motion.breakpoints(), force_knots.breakpoints()}), in.settings.max_interval_length);
    EXPECT_EQ(static_cast<int>(intervals.size()), n);
    double err = 0.0;
    for (double t : denseTimes(in.motion.t0(), in.motion.t1(), 200.0))
      err = std::max(err, (in.motion.evaluate(t) - p.input.motion.evaluate(t)).cwiseAbs().maxCoeff());
    EXPECT_LT(err, 5e-3) << n;  // rad: a 5-span quintic follows the generated minimum-jerk motion
  }
  EXPECT_THROW(withUniformIntervals(p.input, 5, 12), InputError);
}

// Claim 1: the continuous formulations' solutions hold densely (cone margin and normal force
// >= -1e-6 N at 1 kHz plus every interval's critical points).
TEST(StudyClaims, ContinuousFormulationsHoldDensely) {
  for (const std::string name : {"hrp2_double_support"}) {
    for (const std::string label : {"continuous-min", "continuous-critical"}) {
      const CaseOutcome o = runCase(shipped(name).input, caseNamed(label));
      SCOPED_TRACE(name + " / " + label);
      ASSERT_TRUE(o.solved()) << o.message;
      EXPECT_GE(o.dense.min_cone_margin, -kFeasibilityTolerance);
      EXPECT_GE(o.dense.min_normal_force, -kFeasibilityTolerance);
    }
  }
}

}  // namespace
}  // namespace contacto::study
