// End to end: optimizeForces on HRP-2 and JVRC-1, double and single support, checked densely with
// the exact functions (ForceEvaluator): Newton-Euler residual (a physical law, independent of the
// parametrization: sum_k [f_k; p_k x f_k] vs. d_f from Newton-Euler), friction cone margins,
// infeasible variants, warm start, bad input.
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/forces/force_nlp.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/nlp/derivative_check.hpp"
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
  const double weight = in.model->weight();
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
  // The upper-body motion accelerates the CoM horizontally: it needs tangential forces. IPOPT
  // detects it in the exchange's first round (150 iterations, measured 2026-12-15).
  TestMotionOptions o;
  o.mu = 0.001;
  ForceOptimizationInput in = makeInput(hrp2Spec(), o);
  in.solver.max_iterations = 500;
  const ForceOptimizationResult r = optimizeForces(in);
  std::cout << "[ infeasible mu ] status " << nlp::toString(r.solver.status) << " (" << r.solver.message << "), "
            << r.solver.iterations << " iterations\n";
  EXPECT_EQ(r.solver.status, SolverStatus::Infeasible) << nlp::toString(r.solver.status);
}

TEST(ForceSolve, CentreOfMassOutsideTheSoleIsReportedInfeasible) {
  // Half-sitting CoM lies between the feet: on the right sole alone it cannot be balanced.
  // Measured 2026-12-15: the pyramid (exchange rows) is declared infeasible in 32 iterations, the
  // sampled exact cone in 7; the exact cone's exchange rows take 662 (IPOPT's restoration phase
  // is slow there, docs/forces.md "Known problems"), too long for a unit test.
  ForceOptimizationInput in = makeInput(hrp2Spec());
  ContactSetOptions co;
  co.mu = 0.7;
  co.root = "RightFoot";
  co.surfaces = {"RightFoot"};
  in.contacts = loadContactSet(robotFile("hrp2", "contacts.yaml"), co);
  in.solver.max_iterations = 500;
  for (const auto& [friction, formulation] : {std::pair{FrictionModel::Pyramid, ConstraintFormulation::ContinuousMin},
                                              {FrictionModel::ExactCone, ConstraintFormulation::Sampled}}) {
    in.settings.friction = friction;
    in.settings.formulation = formulation;
    const ForceOptimizationResult r = optimizeForces(in);
    std::cout << "[ infeasible support, " << toString(friction) << " " << toString(formulation) << " ] status "
              << nlp::toString(r.solver.status) << ", " << r.solver.iterations << " iterations\n";
    EXPECT_EQ(r.solver.status, SolverStatus::Infeasible) << toString(friction) << " " << toString(formulation);
  }
}

// Near the friction frontier of the test motion (mu = 1.1 x the necessary 0.0101) the exchange
// needs several rounds.
ForceOptimizationInput nearFrontierInput() {
  TestMotionOptions o;
  o.mu = 0.0111;
  return makeInput(hrp2Spec(), o);
}

TEST(ForceSolve, IterationLimitIsReported) {
  ForceOptimizationInput in = makeInput(hrp2Spec());
  in.solver.max_iterations = 1;  // IPOPT's limit: the direct rows, or the exchange by IPOPT
  in.settings.exchange_by_ipopt = true;
  EXPECT_EQ(optimizeForces(in).solver.status, SolverStatus::IterationLimit);
  in.settings.strategy = ContinuousStrategy::Direct;
  EXPECT_EQ(optimizeForces(in).solver.status, SolverStatus::IterationLimit);
  // The active-set rounds are bounded by the number of rounds.
  ForceOptimizationInput near = nearFrontierInput();
  near.settings.max_exchange_rounds = 1;
  const ForceOptimizationResult r = optimizeForces(near);
  EXPECT_EQ(r.solver.status, SolverStatus::IterationLimit) << r.solver.message;
  EXPECT_EQ(r.exchange_rounds, 1);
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
  ForceOptimizationInput in = makeInput(hrp2Spec());
  in.settings.exchange_by_ipopt = true;  // every IPOPT iteration
  int calls = 0;
  const ForceOptimizationResult r = optimizeForces(in, [&](const IterationInfo&) { return ++calls < 2; });
  EXPECT_EQ(r.solver.status, SolverStatus::UserStop);
  EXPECT_EQ(calls, 2);
  // The active-set rounds: one call per round, with its number and rows.
  std::vector<IterationInfo> seen;
  const ForceOptimizationResult near = optimizeForces(nearFrontierInput(), [&](const IterationInfo& info) {
    seen.push_back(info);
    return seen.size() < 2;
  });
  EXPECT_EQ(near.solver.status, SolverStatus::UserStop) << near.solver.message;
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(near.exchange_rounds, 2);
  EXPECT_EQ(seen[0].round, 1);
  EXPECT_EQ(seen[1].round, 2);
  EXPECT_GT(seen[1].constraints, seen[0].constraints);
  EXPECT_EQ(seen[1].iteration, near.solver.iterations);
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
  const double weight = in.model->weight();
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
  EXPECT_THROW(ev.evaluate(3.0, s), LogicError);  // the caller's time is wrong: a broken precondition
}

// ---- exchange strategy (docs/forces.md "Exchange") ---------------------------------------------

// Near the friction frontier the cones are active: the exchange loop must still converge, and
// its solution must hold densely on the exact functions (not only on the Taylor models).
TEST(ForceExchange, SolvesNearTheFrictionFrontierAndHoldsDensely) {
  ForceOptimizationInput in = makeInput(hrp2Spec());
  // Necessary friction: the total contact force F = d_f's force part must lie in the cone.
  ForceEvaluator probe(in, BSpline(3, BSpline::clampedUniformKnots(3, 4, in.motion.t0(), in.motion.t1()),
                                   Eigen::MatrixXd::Zero(in.contacts.reducedDimension(), 4)));
  double need = 0.0;
  ForceSample s;
  for (const double t : denseTimes(in, 500.0)) {
    probe.evaluate(t, s);
    need = std::max(need, std::hypot(s.wrench_df(0), s.wrench_df(1)) / s.wrench_df(2));
  }
  ASSERT_GT(need, 0.01);  // the test motion does need friction
  for (const auto formulation : {ConstraintFormulation::ContinuousMin, ConstraintFormulation::ContinuousCritical}) {
    ForceOptimizationInput near = in;
    std::vector<ContactSurface> surfaces = near.contacts.surfaces();
    for (auto& sf : surfaces) sf.mu = 1.1 * need;
    near.contacts = ContactSet(surfaces, near.contacts.root().name);
    near.settings.formulation = formulation;
    const ForceOptimizationResult r = optimizeForces(near);
    ASSERT_TRUE(nlp::isSolved(r.solver.status)) << nlp::toString(r.solver.status) << " " << r.solver.message;
    ForceEvaluator ev(near, r.force_spline);
    const DenseCheck dc = denseCheck(ev, near, r, denseTimes(near));
    std::cout << "[ exchange near frontier, mu = " << 1.1 * need << ", " << toString(formulation) << " ] "
              << r.exchange_rounds << " rounds, " << r.solver.iterations << " iterations, " << r.constraints
              << " rows, Taylor-model margin " << r.taylor_min_margin << " N, dense margin " << dc.min_cone_margin
              << " N, max ratio " << dc.max_cone_ratio << "\n";
    EXPECT_GE(r.taylor_min_margin, -near.settings.exchange_tolerance);
    EXPECT_GE(dc.min_cone_margin, -1e-6);
    EXPECT_GE(dc.min_normal_force, -1e-6);
    EXPECT_LT(dc.min_cone_margin, 0.5);  // the cones are really active (else this test proves nothing)
    EXPECT_LE(dc.max_fed_residual, 1e-9 * in.model->weight());
    EXPECT_EQ(r.strategy, ContinuousStrategy::Exchange);
    EXPECT_GT(r.exchange_cuts.rows(), 0);
    // The same loop with IPOPT per round (a second method for the rounds' QPs).
    ForceOptimizationInput by_ipopt = near;
    by_ipopt.settings.exchange_by_ipopt = true;
    const ForceOptimizationResult b = optimizeForces(by_ipopt);
    ASSERT_TRUE(nlp::isSolved(b.solver.status)) << b.solver.message;
    EXPECT_NEAR(r.solver.objective, b.solver.objective, 1e-6 * b.solver.objective);
  }
}

// The exchange rows (fixed points, tangent planes of the cone) have exact derivatives: Jacobian
// and Hessian of the whole NLP against finite differences at a random point.
TEST(ForceExchange, RowsAtFixedPointsAndTangentPlanesMatchFiniteDifferences) {
  ForceOptimizationInput in = makeInput(hrp2Spec());
  in.settings.force_control_points = 8;
  in.settings.regularization = 1e-3;
  auto setup = std::make_shared<const ForceProblemSetup>(in);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  sip::CutSet cuts({setup->slots().size()});
  for (std::size_t k = 0; k < setup->slots().size(); ++k) {
    const FrictionSlot slot = setup->slots()[k];
    const double h = setup->intervals()[static_cast<std::size_t>(slot.interval)].h;
    const bool cone = slot.function == FrictionFunction::Cone;
    for (const auto& [tau, theta] : {std::pair{h * uni(rng), 3 * uni(rng)}, {h * uni(rng), 3 * uni(rng)}, {h, 0.5}})
      ASSERT_TRUE(cuts.add(0, k, {tau, cone ? theta : NAN}, h));
  }
  ForceNlp nlp(setup, cuts);
  EXPECT_EQ(nlp.problem().numConstraints(), static_cast<Eigen::Index>(setup->intervals().size()) * 8 * 2 * 3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::VectorXd x = nlp.initialPoint();
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += 5.0 * gauss(rng);
  Eigen::VectorXd lambda(nlp.problem().numConstraints());
  for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda(i) = gauss(rng);
  const auto r = nlp::checkDerivatives(nlp.problem(), x, lambda, 0.7, 1e-5);
  EXPECT_LT(r.jacobian.max_rel, 1e-6) << "row " << r.jacobian.worst_row << " col " << r.jacobian.worst_col;
  ASSERT_TRUE(r.hessian_checked);
  EXPECT_LT(r.hessian.max_rel, 1e-6);
  // A tangent-plane row is mu u_n - cos(theta) u_1 - sin(theta) u_2 at its tau, over W: compare
  // one row with its direct evaluation from the surface-frame Taylor coefficients.
  nlp.problem().setVariables(x);
  Eigen::VectorXd g(nlp.problem().numConstraints());
  nlp.constraints().evaluate(g);
  const auto& iv = setup->intervals()[0];
  const auto& pm = iv.points[0];
  Eigen::MatrixXd u(3, setup->order() + 1);
  setup->constraintForceCoefficients(iv, pm, x, u);
  // rows of interval 0, point 0: normal (3 rows), then cone faces (3 rows); the third cone row is at tau = h, theta = 0.5
  double v[3];
  for (int a = 0; a < 3; ++a) {
    double acc = 0.0;
    for (int m = setup->order(); m >= 0; --m) acc = acc * iv.h + u(a, m);
    v[a] = acc;
  }
  const double expected = (setup->mu(pm.point) * v[2] - std::cos(0.5) * v[0] - std::sin(0.5) * v[1]) / setup->referenceForce();
  EXPECT_NEAR(g(5), expected, 1e-12 * (1.0 + std::abs(expected)));
}

// User-given interval boundaries are the optimizer's intervals; one that would straddle a knot
// is refused, naming the field.
TEST(ForceIntervalsFixed, BoundariesAreUsedAndKnotsMustBeBoundaries) {
  ForceOptimizationInput in = makeInput(hrp2Spec());
  const ForceProblemSetup automatic(in);
  std::vector<double> b = {in.motion.t0()};
  for (const auto& [ta, tb] : automatic.intervalBounds()) {
    b.push_back(0.5 * (ta + tb));  // every automatic interval split in two
    b.push_back(tb);
  }
  in.settings.interval_boundaries = b;
  const ForceProblemSetup fixed(in);
  ASSERT_EQ(fixed.intervals().size(), b.size() - 1);
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    EXPECT_DOUBLE_EQ(fixed.intervals()[i].t_a, b[i]);
    EXPECT_DOUBLE_EQ(fixed.intervals()[i].t_b, b[i + 1]);
  }
  const ForceOptimizationResult r = optimizeForces(in);
  EXPECT_TRUE(nlp::isSolved(r.solver.status));
  EXPECT_EQ(r.intervals.size(), b.size() - 1);
  // Drop an interior knot: the interval around it straddles it.
  std::vector<double> bad = {b.front()};
  for (std::size_t i = 2; i < b.size(); i += 2) bad.push_back(b[i]);  // knots only ...
  bad.erase(bad.begin() + 3);                                         // ... minus one
  in.settings.interval_boundaries = bad;
  try {
    const ForceProblemSetup s(in);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("settings.interval_boundaries"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("straddle"), std::string::npos) << e.what();
  }
}
