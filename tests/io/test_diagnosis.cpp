// The per-instant friction check (forces/friction_diagnosis.hpp, docs/diagnosis.md) on the shipped
// scenarios, against independent references: the net-wrench lower bound (Newton–Euler on d_f
// alone), the force distributions of real continuous solutions (every densely feasible solution is
// a distribution at every instant, so it needs at least mu*(t) there), the continuous-min frontier
// on the single-support motion, a centre of pressure computed here from d_f leaving the support,
// and the CLI's exit codes.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "contacto/contact/wrench.hpp"
#include "contacto/forces/friction_diagnosis.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "io_test_paths.hpp"
#include "testing/cli.hpp"

namespace contacto {
namespace {

using testing::examplesDir;

io::ScenarioProblem problemOf(const std::string& name) {
  return io::buildScenarioProblem(io::loadScenario(examplesDir() / (name + ".yaml")));
}

/// The net-wrench bound of tests/study/test_study.cpp (one flat support, or coplanar ones with a
/// common normal): mu >= max(|F_t|, |M_n(c)| / r_max) / F_n at every instant where its premise
/// holds (every normal equal to the first within 1e-9, every point on its plane within 1e-9 m);
/// `applicable` counts those instants.
double netWrenchBound(const ForceOptimizationInput& input, const std::vector<double>& times, int* applicable = nullptr) {
  const int dim = static_cast<int>(input.contacts.reducedDimension());
  const int p = input.settings.force_degree, n = input.settings.force_control_points;
  ForceEvaluator evaluator(input, BSpline(p, BSpline::clampedUniformKnots(p, n, input.motion.t0(), input.motion.t1()),
                                          Eigen::MatrixXd::Zero(dim, n)));
  ForceSample s;
  double bound = 0.0;
  for (double t : times) {
    evaluator.evaluate(t, s);
    const Eigen::Vector3d nrm = s.points.front().normal_inward;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const PointSample& q : s.points) c += q.position / static_cast<double>(s.points.size());
    bool flat = true;
    for (const PointSample& q : s.points)
      flat = flat && (q.normal_inward - nrm).norm() <= 1e-9 && std::abs((q.position - c).dot(nrm)) <= 1e-9;
    if (!flat) continue;
    if (applicable) ++*applicable;
    double r_max = 0.0;
    for (const PointSample& q : s.points) {
      const Eigen::Vector3d d = q.position - c;
      r_max = std::max(r_max, (d - d.dot(nrm) * nrm).norm());
    }
    const Eigen::Vector3d F = s.wrench_df.head<3>();
    const Eigen::Vector3d Mc = s.wrench_df.tail<3>() - c.cross(F);
    const double fn = nrm.dot(F);
    bound = std::max(bound, std::max((F - fn * nrm).norm(), std::abs(nrm.dot(Mc)) / r_max) / fn);
  }
  return bound;
}

TEST(Diagnosis, ShippedMotionsNeedAtLeastTheNetWrenchBoundAndAreFastToCheck) {
  for (const std::string name : {"hrp2_double_support", "hrp2_single_support", "hrp2_sway", "jvrc1_double_support",
                                 "jvrc1_single_support", "jvrc1_sway"}) {
    SCOPED_TRACE(name);
    const io::ScenarioProblem p = problemOf(name);
    const auto times = io::outputTimes(p.input.motion.t0(), p.input.motion.t1(), 1000.0);
    const FrictionDiagnosis d = diagnoseFriction(p.input, times);
    int applicable = 0;
    const double bound = netWrenchBound(p.input, times, &applicable);
    int refined = 0;
    for (const InstantDiagnosis& i : d.instants) refined += i.refined;
    std::printf("%-22s max mu* %.6g at t = %.4f s, net-wrench bound %.6g (%d flat instants), %zu instants (%d "
                "refined) in %.3f s, %ld LPs, %ld pivots\n",
                name.c_str(), d.max_instant_mu, d.t_max_instant_mu, bound, applicable, d.instants.size(), refined,
                d.time_s, d.linear_programs, d.simplex_pivots);
    EXPECT_TRUE(d.per_instant_feasible);  // mu = 0.7 everywhere
    EXPECT_TRUE(d.forces_exist);
    EXPECT_EQ(d.not_converged_instants, 0);
    EXPECT_GE(d.max_instant_mu, bound * (1.0 - 1e-9));
    EXPECT_GE(d.instants.size(), times.size());
    EXPECT_NE(d.advice.find("every instant is feasible"), std::string::npos) << d.advice;
  }
}

// A densely feasible continuous solution is a force distribution at every instant: its worst
// ratio at t (with the cones scaled as the scenario's) is an upper bound of mu*(t), so no solution
// and no frontier can go below max mu*(t). Checked on the continuous-min solutions of the sways.
TEST(Diagnosis, NoContinuousSolutionNeedsLessFrictionThanAnyInstant) {
  for (const std::string name : {"hrp2_sway", "hrp2_single_support"}) {
    SCOPED_TRACE(name);
    const io::ScenarioProblem p = problemOf(name);
    const ForceOptimizationResult r = optimizeForces(p.input);
    ASSERT_TRUE(nlp::isSolved(r.solver.status));
    const auto times = io::outputTimes(p.input.motion.t0(), p.input.motion.t1(), 500.0);
    const FrictionDiagnosis d = diagnoseFriction(p.input, times);
    ForceEvaluator evaluator(p.input, r.force_spline);
    ForceSample s;
    double worst_solution = 0.0;
    for (const InstantDiagnosis& i : d.instants) {
      evaluator.evaluate(i.t, s);
      double ratio = 0.0;
      for (const PointSample& q : s.points) {
        const double fn = q.normal_inward.dot(q.force);
        const double ft = (q.force - fn * q.normal_inward).norm();
        ratio = std::max(ratio, fn > 0 ? ft / fn : (ft > 0 ? INFINITY : 0.0));
      }
      worst_solution = std::max(worst_solution, ratio);
      EXPECT_GE(ratio, i.lower * (1.0 - 1e-9)) << "t = " << i.t;  // the certified lower bound holds
    }
    std::printf("%s: solution's max |f_t|/f_n %.6g >= max mu* %.6g\n", name.c_str(), worst_solution, d.max_instant_mu);
    EXPECT_GE(worst_solution, d.max_instant_mu * (1.0 - 1e-3));
  }
}

// The paper's single-support motion: the continuous-min friction frontier (bisection on mu, as in
// docs/results.md) is at least max mu*(t), and a solve just below max mu*(t) does not succeed densely.
TEST(Diagnosis, ContinuousMinFrontierIsAtLeastTheLargestInstantMu) {
  io::ScenarioProblem p = problemOf("hrp2_single_support");
  const auto times = io::outputTimes(p.input.motion.t0(), p.input.motion.t1(), 1000.0);
  const FrictionDiagnosis d = diagnoseFriction(p.input, times);
  // Frontier by a coarse bisection on mu in [max mu* / 4, 4 max mu*], each solve capped.
  auto solvesDensely = [&](double mu) {
    ForceOptimizationInput in = p.input;
    std::vector<ContactSurface> surfaces = in.contacts.surfaces();
    for (auto& s : surfaces) s.mu = mu;
    in.contacts = ContactSet(surfaces, in.contacts.root().name);
    in.solver.max_iterations = 200;
    const ForceOptimizationResult r = optimizeForces(in);
    if (!nlp::isSolved(r.solver.status)) return false;
    ForceEvaluator ev(in, r.force_spline);
    const DenseCheck dc = denseCheck(ev, in, r, times);
    return dc.min_cone_margin >= -1e-6 && dc.min_normal_force >= -1e-6;
  };
  double lo = d.max_instant_mu / 4, hi = d.max_instant_mu * 4;
  ASSERT_TRUE(solvesDensely(hi));
  while (hi / lo > 1.02) {
    const double mid = std::sqrt(lo * hi);
    (solvesDensely(mid) ? hi : lo) = mid;
  }
  std::printf("hrp2_single_support: continuous-min frontier in [%.6g, %.6g], max mu* %.6g\n", lo, hi, d.max_instant_mu);
  EXPECT_GE(hi, d.max_instant_mu * (1.0 - 1e-3));
  EXPECT_FALSE(solvesDensely(d.max_instant_mu * 0.98));
}

/// The first time the centre of pressure, computed from d_f alone for forces on the ground z = 0
/// (y_cop = M_x / F_z), leaves [min, max] of the contact points' y (two axis-aligned rectangular
/// soles side by side: their hull spans that y range at the CoP's x); -1 if it never does.
double firstCopOutside(const ForceOptimizationInput& input, const std::vector<double>& times) {
  const int dim = static_cast<int>(input.contacts.reducedDimension());
  const int fp = input.settings.force_degree, fn = input.settings.force_control_points;
  ForceEvaluator ev(input, BSpline(fp, BSpline::clampedUniformKnots(fp, fn, input.motion.t0(), input.motion.t1()),
                                   Eigen::MatrixXd::Zero(dim, fn)));
  ForceSample sample;
  for (double t : times) {
    ev.evaluate(t, sample);
    double y_min = 1e9, y_max = -1e9;
    for (const PointSample& q : sample.points) {
      y_min = std::min(y_min, q.position.y());
      y_max = std::max(y_max, q.position.y());
    }
    const double y_cop = sample.wrench_df[3] / sample.wrench_df[2];  // M_x = y F_z for forces on z = 0
    if (y_cop < y_min || y_cop > y_max) return t;
  }
  return -1.0;
}

double firstNoForces(const FrictionDiagnosis& d) {
  for (const InstantDiagnosis& i : d.instants)
    if (i.status == InstantFrictionStatus::NoForces) return i.t;
  return -1.0;
}

// The shipped infeasible example (mu = 0.02, a 2 s sway): infeasible as a motion. Which way is
// decided independently by the CoP computed here: where it leaves the soles no forces exist at all.
TEST(Diagnosis, TheInfeasibleSwayIsInfeasibleAsAMotion) {
  const io::ScenarioProblem p = problemOf("hrp2_sway_infeasible");
  const auto times = io::outputTimes(p.input.motion.t0(), p.input.motion.t1(), 1000.0);
  const FrictionDiagnosis d = diagnoseFriction(p.input, times);
  EXPECT_FALSE(d.per_instant_feasible);
  EXPECT_GT(d.max_instant_mu, 0.02);
  ASSERT_FALSE(d.worst_instants.empty());
  EXPECT_NE(d.advice.find("the motion itself is infeasible at t = "), std::string::npos) << d.advice;
  const double t_out = firstCopOutside(p.input, times);
  std::printf("CoP leaves the support at t = %.4f s (-1: never); no forces from t = %.4f s\n%s\n", t_out,
              firstNoForces(d), d.advice.c_str());
  if (t_out >= 0.0) {
    EXPECT_FALSE(d.forces_exist);
    EXPECT_NEAR(firstNoForces(d), t_out, 1.5e-3);
    EXPECT_NE(d.advice.find("whatever the friction"), std::string::npos) << d.advice;
  } else {
    EXPECT_TRUE(d.forces_exist);
    EXPECT_NE(d.advice.find("within the friction cones"), std::string::npos) << d.advice;
  }
}

// Shrunken soles (scale 0.45): the sway's centre of pressure (computed here from d_f, ground at
// z = 0) leaves the convex hull of the sole corners; the diagnosis must find no forces exactly there.
TEST(Diagnosis, ACentreOfPressureOutsideTheSupportIsFoundAtTheRightTime) {
  io::Scenario s = io::loadScenario(examplesDir() / "hrp2_sway.yaml");
  s.contacts.scale = 0.45;
  const io::ScenarioProblem p = io::buildScenarioProblem(s);
  const auto times = io::outputTimes(p.input.motion.t0(), p.input.motion.t1(), 1000.0);
  const FrictionDiagnosis d = diagnoseFriction(p.input, times);
  // Independent: CoP y against the hull of the sole corners.
  const double first_outside = firstCopOutside(p.input, times);
  ASSERT_GT(first_outside, 0.0) << "test setup: the CoP should leave the shrunken support";
  EXPECT_FALSE(d.forces_exist);
  EXPECT_FALSE(d.per_instant_feasible);
  const double first_none = firstNoForces(d);
  std::printf("CoP leaves the support at t = %.4f s; diagnosis: no forces from t = %.4f s\n%s\n", first_outside,
              first_none, d.advice.c_str());
  EXPECT_NEAR(first_none, first_outside, 1.5e-3);
  EXPECT_NE(d.advice.find("no contact forces can balance it, whatever the friction"), std::string::npos) << d.advice;
}

TEST(Diagnosis, CliExitCodesAndOutputs) {
  CONTACTO_REQUIRE_CLI();
  const auto ok = testing::runCli("diagnose " + testing::shellQuote((examplesDir() / "hrp2_double_support.yaml").string()));
  EXPECT_EQ(ok.code, 0) << ok.all();
  EXPECT_NE(ok.out.find("every instant is feasible"), std::string::npos) << ok.out;
  const auto bad = testing::runCli("diagnose " + testing::shellQuote((examplesDir() / "hrp2_sway_infeasible.yaml").string()));
  EXPECT_EQ(bad.code, 3) << bad.all();
  EXPECT_NE(bad.out.find("the motion itself is infeasible at t = "), std::string::npos) << bad.out;
  EXPECT_EQ(testing::runCli("diagnose /nonexistent/scenario.yaml").code, 2);
  EXPECT_EQ(testing::runCli("diagnose " + testing::shellQuote((examplesDir() / "hrp2_sway.yaml").string()) + " --mu -1").code, 2);
  // --out: a new folder receives diagnosis.json (the report's fields), diagnosis.csv and the figure.
  const testing::TempDir tmp("diagnose");
  const auto out = tmp.path / "d";
  testing::CliOptions as_user;
  as_user.unprivileged_in = &tmp;
  const auto r = testing::runCli("diagnose " + testing::shellQuote((examplesDir() / "hrp2_sway_infeasible.yaml").string()) +
                                     " --out " + testing::shellQuote(out.string()),
                                 as_user);
  EXPECT_EQ(r.code, 3) << r.all();
  const nlohmann::json j = nlohmann::json::parse(testing::readText(out / "diagnosis.json"));
  for (const char* key : {"per_instant_feasible", "max_instant_mu", "t_max_instant_mu", "worst_instants", "advice"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j["per_instant_feasible"].get<bool>());
  EXPECT_TRUE(std::filesystem::is_regular_file(out / "diagnosis.csv"));
  if (j["figures"]["made"].get<bool>()) {
    EXPECT_TRUE(std::filesystem::is_regular_file(out / "friction_needed.png"));
  }
}

}  // namespace
}  // namespace contacto
