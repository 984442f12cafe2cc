// End to end: optimizeForces on HRP-2 and JVRC-1, double and single support, checked densely with
// the exact functions (ForceEvaluator): Newton-Euler residual (a physical law, independent of the
// parametrization: sum_k [f_k; p_k x f_k] vs. d_f from Newton-Euler), friction cone margins,
// infeasible variants, warm start, bad input.
#include <cmath>
#include <functional>
#include <iostream>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/forces/force_optimization.hpp"
#include "scenarios.hpp"

using namespace contacto;
using namespace contacto::testing;

namespace {

std::vector<double> denseTimes(const ForceOptimizationInput& in, double rate = 1000.0) {
  const double T = in.motion.t1() - in.motion.t0();
  const int n = static_cast<int>(std::ceil(T * rate));
  std::vector<double> t(n + 1);
  for (int i = 0; i <= n; ++i) t[i] = in.motion.t0() + T * i / n;
  return t;
}

void expectSolvedAndValid(const ForceOptimizationInput& in, const std::string& label, bool continuous = true) {
  const ForceOptimizationResult r = optimizeForces(in);
  ASSERT_TRUE(nlp::isSolved(r.solver.status)) << label << ": " << nlp::toString(r.solver.status) << " "
                                              << r.solver.message;
  ForceEvaluator ev(in, r.force_spline);
  const DenseCheck dc = denseCheck(ev, in, r, denseTimes(in));
  const double weight = in.model->totalMass() * 9.81;
  std::cout << "[ " << label << " ] iterations " << r.solver.iterations << ", setup " << r.setup_time_s * 1e3
            << " ms, solve " << r.solve_time_s * 1e3 << " ms, objective " << r.solver.objective << ", intervals "
            << r.intervals.size() << ", max FED residual " << dc.max_fed_residual << " N (" << dc.max_fed_residual / weight
            << " of the weight), min f_n " << dc.min_normal_force << " N, min cone margin " << dc.min_cone_margin
            << " N at t = " << dc.t_min_cone_margin << ", max cone ratio " << dc.max_cone_ratio << ", samples "
            << dc.samples << "\n";
  EXPECT_LE(dc.max_fed_residual, 1e-9 * weight) << label;
  EXPECT_GT(dc.samples, 2200);
  if (continuous) {
    EXPECT_GE(dc.min_cone_margin, -1e-6) << label;
    EXPECT_GE(dc.min_normal_force, -1e-6) << label;
  }
  // The force spline has the documented size; the objective is the reported integral (> 0).
  EXPECT_EQ(r.force_spline.dimension(), in.contacts.reducedDimension());
  EXPECT_EQ(r.variables, in.contacts.reducedDimension() * in.settings.force_control_points);
  EXPECT_GT(r.solver.objective, 0.0);
}

}  // namespace

TEST(ForceSolve, Hrp2DoubleSupportContinuousMin) {
  expectSolvedAndValid(makeInput(hrp2Spec()), "hrp2 double continuous-min");
}

TEST(ForceSolve, Hrp2SingleSupportContinuousMin) {
  TestMotionOptions o;
  o.single_support = true;
  expectSolvedAndValid(makeInput(hrp2Spec(), o), "hrp2 single continuous-min");
}

TEST(ForceSolve, Jvrc1DoubleAndSingleSupport) {
  expectSolvedAndValid(makeInput(jvrc1Spec()), "jvrc1 double continuous-min");
  TestMotionOptions o;
  o.single_support = true;
  expectSolvedAndValid(makeInput(jvrc1Spec(), o), "jvrc1 single continuous-min");
}

TEST(ForceSolve, PyramidAndHullAreConservative) {
  ForceOptimizationInput in = makeInput(hrp2Spec());
  in.settings.friction = FrictionModel::Pyramid;
  expectSolvedAndValid(in, "hrp2 double pyramid continuous-min");
  in.settings.friction = FrictionModel::ExactCone;
  in.settings.formulation = ConstraintFormulation::Hull;
  expectSolvedAndValid(in, "hrp2 double hull");
  in.settings.formulation = ConstraintFormulation::Sampled;
  in.settings.samples_per_interval = 2;
  expectSolvedAndValid(in, "hrp2 double sampled(2)", false);
}

TEST(ForceSolve, TinyFrictionIsReportedInfeasible) {
  // The upper-body motion accelerates the CoM horizontally: it needs tangential forces.
  TestMotionOptions o;
  o.mu = 0.001;
  ForceOptimizationInput in = makeInput(hrp2Spec(), o);
  in.solver.max_iterations = 200;
  const ForceOptimizationResult r = optimizeForces(in);
  std::cout << "[ infeasible mu ] status " << nlp::toString(r.solver.status) << " (" << r.solver.message << "), "
            << r.solver.iterations << " iterations\n";
  EXPECT_FALSE(nlp::isSolved(r.solver.status));
  EXPECT_TRUE(r.solver.status == SolverStatus::Infeasible || r.solver.status == SolverStatus::IterationLimit)
      << nlp::toString(r.solver.status);
}

TEST(ForceSolve, CentreOfMassOutsideTheSoleIsReportedInfeasible) {
  // Half-sitting CoM lies between the feet: on the right sole alone it cannot be balanced.
  ForceOptimizationInput in = makeInput(hrp2Spec());
  ContactSetOptions co;
  co.mu = 0.7;
  co.root = "RightFoot";
  co.surfaces = {"RightFoot"};
  in.contacts = loadContactSet(robotFile("hrp2", "contacts.yaml"), co);
  in.solver.max_iterations = 200;
  const ForceOptimizationResult r = optimizeForces(in);
  std::cout << "[ infeasible support ] status " << nlp::toString(r.solver.status) << "\n";
  EXPECT_FALSE(nlp::isSolved(r.solver.status));
  EXPECT_TRUE(r.solver.status == SolverStatus::Infeasible || r.solver.status == SolverStatus::IterationLimit)
      << nlp::toString(r.solver.status);
}

TEST(ForceSolve, IterationLimitIsReported) {
  ForceOptimizationInput in = makeInput(hrp2Spec());
  in.solver.max_iterations = 1;
  const ForceOptimizationResult r = optimizeForces(in);
  EXPECT_EQ(r.solver.status, SolverStatus::IterationLimit);
}

TEST(ForceSolve, WarmStartConvergesFromThePreviousSolution) {
  ForceOptimizationInput in = makeInput(hrp2Spec());
  const ForceOptimizationResult cold = optimizeForces(in);
  ASSERT_TRUE(nlp::isSolved(cold.solver.status));
  in.solver.warm_start = true;
  const ForceOptimizationResult warm = optimizeForces(in, cold);
  ASSERT_TRUE(nlp::isSolved(warm.solver.status)) << nlp::toString(warm.solver.status);
  std::cout << "[ warm start ] cold " << cold.solver.iterations << " iterations, warm " << warm.solver.iterations
            << "\n";
  EXPECT_LE(warm.solver.iterations, cold.solver.iterations);
  EXPECT_NEAR(warm.solver.objective, cold.solver.objective, 1e-5 * cold.solver.objective);
}

TEST(ForceSolve, ProgressCallbackSeesEveryIterationAndCanStop) {
  const ForceOptimizationInput in = makeInput(hrp2Spec());
  int calls = 0;
  const ForceOptimizationResult r = optimizeForces(in, [&](const IterationInfo&) { return ++calls < 2; });
  EXPECT_EQ(r.solver.status, SolverStatus::UserStop);
  EXPECT_EQ(calls, 2);
}

TEST(ForceSolve, BadInputIsAnInputErrorNamingTheField) {
  const ForceOptimizationInput good = makeInput(hrp2Spec());
  auto expectError = [&](ForceOptimizationInput in, const std::string& needle) {
    try {
      (void)optimizeForces(in);
      ADD_FAILURE() << "expected InputError mentioning " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  {
    ForceOptimizationInput in = good;
    in.root_link = "LLEG_LINK5";
    expectError(in, "root_link");
  }
  {
    ForceOptimizationInput in = good;
    in.root_link = "NO_SUCH_LINK";
    expectError(in, "NO_SUCH_LINK");
  }
  {
    ForceOptimizationInput in = good;
    in.model.reset();
    expectError(in, "input.model");
  }
  {
    ForceOptimizationInput in = good;
    in.motion = BSpline(3, BSpline::clampedUniformKnots(3, 4, 0.0, 1.0), Eigen::MatrixXd::Zero(2, 4));
    expectError(in, "input.motion");
  }
  {
    ForceOptimizationInput in = good;
    std::vector<ContactSurface> surfaces = in.contacts.surfaces();
    surfaces[1].link = "NOT_A_LINK";
    in.contacts = ContactSet(surfaces, "RightFoot");
    expectError(in, "NOT_A_LINK");
  }
  for (const auto& [field, mutate] : std::vector<std::pair<std::string, std::function<void(ForceProblemSettings&)>>>{
           {"force_degree", [](ForceProblemSettings& s) { s.force_degree = 0; }},
           {"force_control_points", [](ForceProblemSettings& s) { s.force_control_points = 3; }},
           {"max_interval_length", [](ForceProblemSettings& s) { s.max_interval_length = -1; }},
           {"taylor_order", [](ForceProblemSettings& s) { s.taylor_order = 9; }},
           {"samples_per_interval",
            [](ForceProblemSettings& s) {
              s.formulation = ConstraintFormulation::Sampled;
              s.samples_per_interval = 0;
            }},
           {"regularization", [](ForceProblemSettings& s) { s.regularization = -1; }}}) {
    ForceOptimizationInput in = good;
    mutate(in.settings);
    expectError(in, "settings." + field);
  }
  EXPECT_THROW(parseFormulation("continuous"), InputError);
  EXPECT_EQ(parseFormulation("continuous-critical"), ConstraintFormulation::ContinuousCritical);
  for (const auto f : {ConstraintFormulation::ContinuousMin, ConstraintFormulation::ContinuousCritical,
                       ConstraintFormulation::Sampled, ConstraintFormulation::Hull})
    EXPECT_EQ(parseFormulation(toString(f)), f);
}

TEST(ForceEvaluatorTest, NewtonEulerHoldsForAnyForceSplineAndPointsFollowTheRobot) {
  // Eq. (11) satisfies Newton-Euler for ANY f~: random control points, exact residual ~ rounding.
  const ForceOptimizationInput in = makeInput(hrp2Spec());
  Eigen::MatrixXd P = Eigen::MatrixXd::Random(18, 20) * 200.0;
  const BSpline fs(3, BSpline::clampedUniformKnots(3, 20, in.motion.t0(), in.motion.t1()), P);
  ForceEvaluator ev(in, fs);
  ForceSample s;
  const double weight = in.model->totalMass() * 9.81;
  for (double t = 0.0; t <= 2.2; t += 0.05) {
    ev.evaluate(t, s);
    EXPECT_LE(s.fed_residual.cwiseAbs().maxCoeff(), 1e-9 * weight) << t;
    ASSERT_EQ(s.points.size(), 8u);
    EXPECT_EQ(s.points[0].contact, "RightFoot");
    EXPECT_EQ(s.points[4].contact, "LeftFoot");
    // soles stay on the ground (z = 0), normals point up into the robot
    for (const auto& p : s.points) {
      EXPECT_NEAR(p.position.z(), 0.0, 1e-6);  // half-sitting base height is given to 1e-6 m
      EXPECT_NEAR(p.normal_inward.z(), 1.0, 1e-9);
    }
  }
  EXPECT_THROW(ev.evaluate(3.0, s), NumericError);
}
