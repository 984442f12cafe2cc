// The study's claims on the shipped scenarios (examples/*.yaml), and its helpers against
// independent references (closed-form line fits, hand-made tables, the forces layer's intervals).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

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
#include "testing/temp_dir.hpp"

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
  const contacto::testing::TempDir tmp("study_cmp");
  const fs::path dir = tmp / "compare";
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

TEST(StudyFit, PowerLawRecoversTheExponent) {
  // y = 0.003 x^1.5 exactly: log-log slope 1.5, intercept log 0.003.
  const std::vector<double> x{5, 10, 20, 40, 80};
  std::vector<double> y;
  for (double v : x) y.push_back(0.003 * std::pow(v, 1.5));
  const LinearFit f = fitPowerLaw(x, y);
  EXPECT_NEAR(f.slope, 1.5, 1e-12);
  EXPECT_NEAR(f.intercept, std::log(0.003), 1e-12);
  EXPECT_THROW(fitPowerLaw({1, 2}, {0.0, 1.0}), InputError);
}

// The study's bounds on a solve: the iteration cap and the wall-clock limit end the solve with
// the matching status (never "solved"), and bad limits are rejected.
TEST(StudyLimits, CapsEndTheSolveWithTheirStatus) {
  const ForceOptimizationInput& in = shipped("hrp2_double_support").input;
  const FormulationCase critical = caseNamed("continuous-critical");  // ~20 iterations uncapped
  SolveLimits capped;
  capped.max_iterations = 2;
  const CaseOutcome a = runCase(in, critical, 200.0, capped);
  EXPECT_EQ(a.status, SolverStatus::IterationLimit);
  EXPECT_LE(a.iterations, 2);
  EXPECT_FALSE(a.solved());
  SolveLimits timed;
  timed.wall_time_s = 1e-9;  // exceeded at the first iteration callback
  const CaseOutcome b = runCase(in, critical, 200.0, timed);
  EXPECT_EQ(b.status, SolverStatus::TimeLimit);
  EXPECT_FALSE(b.solved());
  EXPECT_NE(b.message.find("wall-clock"), std::string::npos);
  SolveLimits bad;
  bad.max_iterations = -1;
  EXPECT_THROW(withLimits(in, bad), InputError);
  bad = {};
  bad.ipopt_options["mumps_mem_percent"] = "ten";
  EXPECT_THROW(runCase(in, critical, 200.0, bad), InputError);
}

// Claim 0 (unchanged problem): at the scenario's own mu both continuous formulations solve and
// hold densely (cone margin and normal force >= -1e-6 N at 1 kHz plus every critical point).
TEST(StudyClaims, ContinuousFormulationsHoldDenselyAtTheScenarioMu) {
  for (const std::string label : {"continuous-min", "continuous-critical"}) {
    const CaseOutcome o = runCase(shipped("hrp2_double_support").input, caseNamed(label));
    SCOPED_TRACE(label);
    ASSERT_TRUE(o.solved()) << o.message;
    EXPECT_GE(o.dense.min_cone_margin, -kFeasibilityTolerance);
    EXPECT_GE(o.dense.min_normal_force, -kFeasibilityTolerance);
  }
}

// ---- The study's claims at the friction frontier, on the shipped HRP-2 single-support motion:
// the one shipped motion with a non-trivial friction frontier (its net contact force needs
// |F_t| / F_n ~ 0.002) on which every formulation but continuous-critical solves quickly. Coarse
// geometric bisection (5 %) on mu in [0.0005, 0.7]; each solve capped at 150 iterations.
// docs/results.md reports the same quantities on every shipped motion, where some of these claims
// fail (jvrc1: continuous-min stalls near its frontier, so the hull gets lower).

constexpr double kRelativeTolerance = 0.05;

FrontierSettings coarseMuSettings() {
  FrontierSettings fs;
  fs.parameter = FrontierParameter::FrictionCoefficient;
  fs.lower = 0.0005;
  fs.upper = 0.7;
  fs.tolerance = 1e-6;
  fs.relative_tolerance = kRelativeTolerance;
  fs.rate = 1000.0;
  fs.limits.max_iterations = 150;
  fs.limits.wall_time_s = 60.0;
  fs.limits.mumps_mem_percent = 10;
  return fs;
}

/// Frontier of one formulation on hrp2_single_support, computed once per test program.
const FrontierResult& singleSupportFrontier(const std::string& label) {
  static std::map<std::string, FrontierResult> cache;
  auto it = cache.find(label);
  if (it == cache.end())
    it = cache.emplace(label, findFrontier(shipped("hrp2_single_support").input, caseNamed(label), coarseMuSettings()))
             .first;
  return it->second;
}

/// A physical lower bound on any mu that admits forces in the cones, independent of every
/// formulation, from the net contact wrench d_f alone (Newton-Euler on the motion, however it is
/// shared) on one flat support with normal n: the total friction sum_k |f_t,k| <= mu sum_k f_n,k =
/// mu F_n must produce both the tangential force (|F_t| <= sum |f_t,k|) and the moment about the
/// normal through the points' centroid c (|M_n(c)| <= r_max sum |f_t,k|, r_max = the largest
/// distance of a point from c). So mu >= max_t max(|F_t|, |M_n(c)| / r_max) / F_n.
double netWrenchFrictionBound(const ForceOptimizationInput& input) {
  const int dim = 3 * static_cast<int>(input.contacts.pointCount()) - 6;
  const int degree = input.settings.force_degree, cps = input.settings.force_control_points;
  // d_f depends on the motion only: a zero f~ spline is enough for the evaluator.
  const BSpline zero(degree, BSpline::clampedUniformKnots(degree, cps, input.motion.t0(), input.motion.t1()),
                     Eigen::MatrixXd::Zero(dim, cps));
  ForceEvaluator evaluator(input, zero);
  ForceSample sample;
  double bound = 0.0;
  for (double t : denseTimes(input.motion.t0(), input.motion.t1(), 1000.0)) {
    evaluator.evaluate(t, sample);
    const Eigen::Vector3d n = sample.points.front().normal_inward;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const PointSample& p : sample.points) c += p.position / static_cast<double>(sample.points.size());
    double r_max = 0.0;
    for (const PointSample& p : sample.points) {
      const Eigen::Vector3d d = p.position - c;
      r_max = std::max(r_max, (d - d.dot(n) * n).norm());
    }
    const Eigen::Vector3d force = sample.wrench_df.head<3>();
    const Eigen::Vector3d moment_c = sample.wrench_df.tail<3>() - c.cross(force);  // M_O is about the origin
    const double fn = n.dot(force);
    EXPECT_GT(fn, 0.0);
    const double friction_needed = std::max((force - fn * n).norm(), std::abs(n.dot(moment_c)) / r_max);
    bound = std::max(bound, friction_needed / fn);
  }
  return bound;
}

// (a) The hull (ref. [2]) is conservative: its smallest solved mu is at least continuous-min's.
TEST(StudyClaims, HullNeedsAtLeastTheFrictionOfContinuousMin) {
  const FrontierResult& cmin = singleSupportFrontier("continuous-min");
  const FrontierResult& hull = singleSupportFrontier("hull");
  ASSERT_TRUE(cmin.found);
  ASSERT_TRUE(hull.found);
  // A real frontier: a failed solve just below each value, not the bracket's end.
  ASSERT_TRUE(std::isfinite(cmin.infeasible_below));
  ASSERT_TRUE(std::isfinite(hull.infeasible_below));
  // Each frontier is known to within the bisection's relative tolerance.
  EXPECT_GE(hull.value, cmin.value * (1.0 - kRelativeTolerance)) << "hull " << hull.value << ", continuous-min "
                                                                 << cmin.value;
}

// Densely feasible solutions exist only above the physical bound: checks the frontier and the dense
// check against Newton-Euler (no formulation involved).
TEST(StudyClaims, DenselyFeasibleFrontiersRespectTheNetWrenchBound) {
  const double bound = netWrenchFrictionBound(shipped("hrp2_single_support").input);
  std::printf("net-wrench friction bound on hrp2_single_support: mu >= %.6g\n", bound);
  EXPECT_GT(bound, 1e-4);  // the motion really needs friction
  for (const std::string label : {"continuous-min", "hull", "sampled-x4"}) {
    const FrontierResult& f = singleSupportFrontier(label);
    SCOPED_TRACE(label);
    ASSERT_TRUE(f.found);
    if (f.at_value.denselyFeasible()) {
      EXPECT_GE(f.value, bound * (1.0 - 1e-9));
    }
  }
}

// (b) Sampled constraints (one per interval) at their smallest mu: the forces violate the cone
// between the samples (the dense check says so, and independently that mu is below what the net
// wrench physically requires, so no force distribution could satisfy the cones there).
TEST(StudyClaims, SampledAtItsSmallestMuViolatesBetweenSamples) {
  const FrontierResult& sampled = singleSupportFrontier("sampled-x1");
  ASSERT_TRUE(sampled.found);
  ASSERT_TRUE(sampled.at_value.solved());
  EXPECT_LT(std::min(sampled.at_value.dense.min_cone_margin, sampled.at_value.dense.min_normal_force),
            -kFeasibilityTolerance);
  EXPECT_GT(sampled.at_value.violation_between_samples, kFeasibilityTolerance);
  EXPECT_LT(sampled.value, netWrenchFrictionBound(shipped("hrp2_single_support").input));
}

// (c) Continuous formulations: wherever a bisection solve reports solved, the dense check of
// that solution holds (cone margin and normal force >= -1e-6 N).
TEST(StudyClaims, ContinuousFormulationsHoldDenselyWhereverSolved) {
  int solved = 0;
  for (const std::string label : {"continuous-min", "continuous-critical"}) {
    for (const FrontierStep& step : singleSupportFrontier(label).steps) {
      if (!nlp::isSolved(step.status)) continue;
      ++solved;
      SCOPED_TRACE(label + " at mu = " + std::to_string(step.value));
      EXPECT_GE(step.min_cone_margin, -kFeasibilityTolerance);
      EXPECT_GE(step.min_normal_force, -kFeasibilityTolerance);
    }
  }
  EXPECT_GE(solved, 4);  // the claim is about something: several solved points, near the frontier too
}

}  // namespace
}  // namespace contacto::study
