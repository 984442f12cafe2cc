// The assembled force problem against independent references: interval construction vs. the
// splines' knots, Jacobian / Hessian vs. central finite differences (nlp::checkDerivatives), the
// exact cost integral vs. dense quadrature of the Taylor model, and the Taylor models of forces
// and constraint functions vs. the exact functions (ForceEvaluator: no Taylor series).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "contacto/contact/friction.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_expansion.hpp"
#include "contacto/forces/force_nlp.hpp"
#include "contacto/nlp/problem.hpp"
#include "contacto/nlp/solve.hpp"
#include "contacto/sip/cut_set.hpp"
#include "contacto/forces/intervals.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/nlp/derivative_check.hpp"
#include "contacto/poly/polynomial.hpp"
#include "scenarios.hpp"

using namespace contacto;
using namespace contacto::testing;

namespace {

double polyAt(const Eigen::MatrixXd& coeffs, int row, double tau) {
  double v = 0.0;
  for (Eigen::Index m = coeffs.cols() - 1; m >= 0; --m) v = v * tau + coeffs(row, m);
  return v;
}

}  // namespace

TEST(ForceIntervals, MergeAndSubdivide) {
  const auto b = mergeBreakpoints({{0.0, 1.0, 2.0}, {0.0, 0.5, 1.0 + 1e-16, 2.0}});
  ASSERT_EQ(b.size(), 4u);
  EXPECT_DOUBLE_EQ(b[1], 0.5);
  const auto iv = subdivideIntervals(b, 0.4);
  // [0, .5] -> 2 pieces, [.5, 1] -> 2, [1, 2] -> 3
  ASSERT_EQ(iv.size(), 7u);
  for (std::size_t i = 0; i < iv.size(); ++i) {
    EXPECT_LE(iv[i].second - iv[i].first, 0.4 + 1e-15);
    if (i > 0) {
      EXPECT_EQ(iv[i].first, iv[i - 1].second);
    }
  }
  EXPECT_EQ(iv.front().first, 0.0);
  EXPECT_EQ(iv.back().second, 2.0);
  // exactly max_length stays one piece
  EXPECT_EQ(subdivideIntervals({0.0, 0.2, 0.4}, 0.2).size(), 2u);
  EXPECT_THROW(subdivideIntervals(b, 0.0), InputError);
  EXPECT_THROW(mergeBreakpoints({{0.0, 1.0}, {0.0, 2.0}}), InputError);
  EXPECT_THROW(mergeBreakpoints({{0.0, 1.0, 0.5}}), InputError);
}

TEST(ForceIntervals, NeverStraddleAKnotOfMotionOrForceSpline) {
  for (const int motionCps : {16, 22, 13}) {
    TestMotionOptions o;
    o.motion_control_points = motionCps;
    ForceOptimizationInput in = makeInput(hrp2Spec(), o);
    in.settings.max_interval_length = 0.15;
    const ForceProblemSetup setup(in);
    std::vector<double> knots = in.motion.breakpoints();
    const BSpline f = setup.forceSpline(Eigen::VectorXd::Zero(setup.numVariables()));
    knots.insert(knots.end(), f.breakpoints().begin(), f.breakpoints().end());
    const double T = in.motion.t1() - in.motion.t0();
    double covered = 0.0;
    for (const auto& iv : setup.intervals()) {
      EXPECT_LE(iv.t_b - iv.t_a, 0.15 * (1 + 1e-12));
      covered += iv.t_b - iv.t_a;
      for (const double k : knots) EXPECT_FALSE(k > iv.t_a + 1e-12 * T && k < iv.t_b - 1e-12 * T) << k;
    }
    EXPECT_NEAR(covered, T, 1e-12);
    if (motionCps == 22) {
      EXPECT_EQ(setup.intervals().size(), 17u);  // aligned uniform knots
    }
  }
}

TEST(ForceProblem, SizesMatchThePaperDoubleSupport) {
  const ForceOptimizationInput in = makeInput(hrp2Spec());
  ForceNlp nlp(in);
  EXPECT_EQ(nlp.setup().reducedDimension(), 18);
  EXPECT_EQ(nlp.problem().numVariables(), 360);  // paper: 360 variables
  const auto ni = static_cast<Eigen::Index>(nlp.setup().intervals().size());
  EXPECT_EQ(nlp.problem().numConstraints(), ni * 8 * 2);  // paper: 176 with N = 11
}

class ForceDerivatives
    : public ::testing::TestWithParam<std::tuple<ConstraintFormulation, FrictionModel, bool, bool>> {};

TEST_P(ForceDerivatives, JacobianAndHessianMatchFiniteDifferences) {
  const auto [formulation, friction, single, envelope] = GetParam();
  TestMotionOptions o;
  o.single_support = single;
  o.motion_control_points = 13;  // knots not aligned with the force spline's: more, shorter intervals
  ForceOptimizationInput in = makeInput(hrp2Spec(), o);
  in.settings.force_control_points = 8;
  in.settings.formulation = formulation;
  in.settings.friction = friction;
  in.settings.samples_per_interval = 3;
  in.settings.regularization = 1e-3;
  in.settings.envelope_hessian = envelope;
  ForceNlp nlp(in);
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::VectorXd x = nlp.initialPoint();
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += 5.0 * gauss(rng);  // N: off the smooth optimum
  Eigen::VectorXd lambda(nlp.problem().numConstraints());
  for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda(i) = gauss(rng);
  const bool exactHessian = formulation == ConstraintFormulation::Sampled || formulation == ConstraintFormulation::Hull ||
                            (formulation == ConstraintFormulation::ContinuousMin && envelope);
  if (exactHessian) {
    // tau free: eq. (17) for the Jacobian of g_min; the Hessian includes the envelope term of
    // rows at a moving interior minimum, so both are exact derivatives of the rows.
    const auto r = nlp::checkDerivatives(nlp.problem(), x, lambda, 0.7, 1e-5);
    EXPECT_LT(r.gradient.max_rel, 1e-6);
    EXPECT_LT(r.jacobian.max_rel, 1e-6) << "row " << r.jacobian.worst_row << " col " << r.jacobian.worst_col;
    ASSERT_TRUE(r.hessian_checked);
    EXPECT_LT(r.hessian.max_rel, 1e-6) << "row " << r.hessian.worst_row << " col " << r.hessian.worst_col;
  } else {
    // Jacobian with tau free: the constraints layer's gradient weights include the motion of the
    // real parts of complex roots of g~' (implicit differentiation).
    const auto r = nlp::checkDerivatives(nlp.problem(), x, lambda, 0.7, 1e-5);
    EXPECT_LT(r.jacobian.max_rel, 1e-6) << "row " << r.jacobian.worst_row << " col " << r.jacobian.worst_col;
    // The Hessian omits the motion of those points (and, without the envelope term, of the
    // minimizers): check it at fixed tau.
    nlp.problem().setVariables(x);
    nlp.constraints().freezeWeights(true);
    const auto rf = nlp::checkDerivatives(nlp.problem(), x, lambda, 0.7, 1e-5);
    EXPECT_LT(rf.hessian.max_rel, 1e-6) << "row " << rf.hessian.worst_row << " col " << rf.hessian.worst_col;
    nlp.constraints().freezeWeights(false);
  }
}

// Composability (ifopt's FillJacobianBlock contract): the force components take their columns from
// the variable layout, so with other variable sets before and after the forces' the NLP is the
// same function of the force variables, and its Jacobian and Hessian match finite differences
// over ALL variables (entries outside the declared structure included, so reading the wrong
// segment of x or declaring the wrong columns fails).
TEST(ForceComponents, ColumnsComeFromTheVariableLayout) {
  TestMotionOptions o;
  o.motion_control_points = 13;
  ForceOptimizationInput in = makeInput(hrp2Spec(), o);
  in.settings.force_control_points = 8;
  in.settings.regularization = 1e-3;
  in.settings.envelope_hessian = true;
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (const ConstraintFormulation formulation : {ConstraintFormulation::ContinuousMin, ConstraintFormulation::Hull}) {
    for (const bool exchange_rows : {false, true}) {
      if (exchange_rows && formulation != ConstraintFormulation::ContinuousMin) continue;
      in.settings.formulation = formulation;
      auto setup = std::make_shared<const ForceProblemSetup>(in);
      sip::CutSet cuts({setup->slots().size()});
      for (std::size_t k = 0; k < setup->slots().size(); ++k) {
        const FrictionSlot slot = setup->slots()[k];
        const double h = setup->intervals()[static_cast<std::size_t>(slot.interval)].h;
        const bool cone = isQuadratic(slot.function);
        cuts.add(0, k, {h * uni(rng), cone ? 3.0 * uni(rng) : NAN}, h);
        cuts.add(0, k, {h, cone ? 0.4 : NAN}, h);
      }
      const Eigen::Index n = setup->numVariables();
      nlp::Problem p;
      p.addVariableSet(nlp::VariableSet("before", 7));
      p.addVariableSet(nlp::VariableSet(kForceVariables, Eigen::VectorXd::Constant(n, -INFINITY),
                                        Eigen::VectorXd::Constant(n, INFINITY), setup->unconstrainedMinimizer()));
      p.addVariableSet(nlp::VariableSet("after", 4));
      if (exchange_rows) {
        p.addConstraintSet(std::make_unique<FrictionConstraints>(*setup, cuts));
      } else {
        p.addConstraintSet(std::make_unique<FrictionConstraints>(*setup));
      }
      p.addCostTerm(std::make_unique<ForceCost>(*setup, ForceNlp::objectiveScale(*setup)));
      p.finalize();
      ASSERT_EQ(p.variables().offset(kForceVariables), 7);
      Eigen::VectorXd x(p.numVariables());
      for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = gauss(rng);
      x.segment(7, n) = setup->unconstrainedMinimizer() + 5.0 * x.segment(7, n);
      Eigen::VectorXd lambda(p.numConstraints());
      for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda(i) = gauss(rng);
      SCOPED_TRACE(toString(formulation) + (exchange_rows ? " exchange rows" : " direct rows"));
      const auto r = nlp::checkDerivatives(p, x, lambda, 0.7, 1e-5);
      EXPECT_LT(r.gradient.max_rel, 1e-6) << "col " << r.gradient.worst_col;
      EXPECT_LT(r.jacobian.max_rel, 1e-6) << "row " << r.jacobian.worst_row << " col " << r.jacobian.worst_col;
      ASSERT_TRUE(r.hessian_checked);
      EXPECT_LT(r.hessian.max_rel, 1e-6) << "row " << r.hessian.worst_row << " col " << r.hessian.worst_col;
      // The same values as the forces-only NLP at the same force variables.
      std::unique_ptr<ForceNlp> alone = exchange_rows ? std::make_unique<ForceNlp>(setup, cuts) : std::make_unique<ForceNlp>(setup);
      const Eigen::VectorXd forces = x.segment(7, n);
      alone->problem().setVariables(forces);
      p.setVariables(x);
      Eigen::VectorXd g(p.numConstraints()), g_alone(alone->problem().numConstraints());
      p.constraints(g);
      alone->problem().constraints(g_alone);
      EXPECT_EQ(g, g_alone);
      EXPECT_EQ(p.objective(), alone->problem().objective());
      Eigen::VectorXd grad(p.numVariables()), grad_alone(n);
      p.gradient(grad);
      alone->problem().gradient(grad_alone);
      EXPECT_EQ(grad.segment(7, n), grad_alone);
      EXPECT_EQ(grad.head(7).norm() + grad.tail(4).norm(), 0.0);
    }
  }
}

namespace {

// The example of docs/architecture.md ("Adding a variable set or a constraint set"), verbatim.
class ForcesStartAtRest final : public nlp::ConstraintSet {
 public:
  explicit ForcesStartAtRest(const ForceProblemSetup& setup)
      : nlp::ConstraintSet("forces_start_at_rest", Eigen::VectorXd::Zero(setup.reducedDimension()),
                           Eigen::VectorXd::Zero(setup.reducedDimension())),
        dims_(setup.reducedDimension()) {}
  void linkWithVariables(const nlp::VariableLayout& vars) override { offset_ = vars.offset(kForceVariables); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    g_ = x.segment(offset_, dims_) - x.segment(offset_ + dims_, dims_);  // sized in the constructor: no allocation
  }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = g_; }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override {
    for (Eigen::Index d = 0; d < dims_; ++d) {
      p.add(d, offset_ + d);          // d g_d / d P_0,d = 1
      p.add(d, offset_ + dims_ + d);  // d g_d / d P_1,d = -1
    }
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    for (Eigen::Index d = 0; d < dims_; ++d) v.segment<2>(2 * d) << 1.0, -1.0;
  }
  // Linear: the default empty Hessian.
 private:
  Eigen::Index dims_, offset_ = 0;
  Eigen::VectorXd g_ = Eigen::VectorXd::Zero(dims_);
};

}  // namespace

// The documented example runs: with another variable set first, the problem whose forces start at
// rest (first force control point = second: a clamped spline's f'(t0) is proportional to P_1 - P_0)
// solves, those control points agree, the constraint binds, and the derivatives match finite differences.
TEST(ForceComponents, ArchitectureExampleAddsAConstraintSet) {
  ForceOptimizationInput in = makeInput(hrp2Spec());
  in.settings.force_control_points = 8;
  in.settings.strategy = ContinuousStrategy::Direct;
  const ForceProblemSetup setup(in);
  const Eigen::Index n = setup.numVariables();
  nlp::Problem problem;
  problem.addVariableSet(nlp::VariableSet("joint_control_points", Eigen::VectorXd::Zero(5),
                                          Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(5)));  // fixed
  problem.addVariableSet(nlp::VariableSet(kForceVariables, Eigen::VectorXd::Constant(n, -INFINITY),
                                          Eigen::VectorXd::Constant(n, INFINITY), setup.unconstrainedMinimizer()));
  problem.addConstraintSet(std::make_unique<FrictionConstraints>(setup));
  problem.addConstraintSet(std::make_unique<ForcesStartAtRest>(setup));
  problem.addCostTerm(std::make_unique<ForceCost>(setup, ForceNlp::objectiveScale(setup)));
  problem.finalize();
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::VectorXd x = problem.initialValues(), lambda(problem.numConstraints());
  for (Eigen::Index i = 5; i < x.size(); ++i) x(i) += gauss(rng);
  for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda(i) = gauss(rng);
  const auto r = nlp::checkDerivatives(problem, x, lambda, 0.7, 1e-5);
  EXPECT_LT(r.jacobian.max_rel, 1e-6);
  nlp::SolverSettings solver;
  solver.mu_init = 1e-4;
  const nlp::SolverResults res = nlp::solve(problem, solver);
  ASSERT_TRUE(nlp::isSolved(res.status)) << res.message;
  const Eigen::Index D = setup.reducedDimension();
  const Eigen::VectorXd forces = res.x.segment(5, n);
  EXPECT_LT((forces.head(D) - forces.segment(D, D)).cwiseAbs().maxCoeff(), 1e-6);
  // The constraint binds: the free optimum does not start at rest (max |P_0 - P_1| = 0.41 N, far
  // above the 1e-6 the solution reaches), and resting costs something.
  const Eigen::VectorXd free_optimum = setup.unconstrainedMinimizer();
  EXPECT_GT((free_optimum.head(D) - free_optimum.segment(D, D)).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_GT(setup.cost(forces), setup.cost(free_optimum));
}

INSTANTIATE_TEST_SUITE_P(
    AllFormulations, ForceDerivatives,
    ::testing::Values(std::make_tuple(ConstraintFormulation::ContinuousMin, FrictionModel::ExactCone, false, false),
                      std::make_tuple(ConstraintFormulation::ContinuousMin, FrictionModel::ExactCone, false, true),
                      std::make_tuple(ConstraintFormulation::ContinuousCritical, FrictionModel::ExactCone, false, false),
                      std::make_tuple(ConstraintFormulation::Sampled, FrictionModel::ExactCone, false, false),
                      std::make_tuple(ConstraintFormulation::Hull, FrictionModel::ExactCone, false, false),
                      std::make_tuple(ConstraintFormulation::ContinuousMin, FrictionModel::Pyramid, false, true),
                      std::make_tuple(ConstraintFormulation::ContinuousMin, FrictionModel::ExactCone, true, true)));

TEST(ForceCost, ExactIntegralMatchesDenseQuadratureOfTheTaylorModel) {
  ForceOptimizationInput in = makeInput(hrp2Spec());
  in.settings.regularization = 0.0;
  const ForceProblemSetup setup(in);
  const Eigen::VectorXd x = setup.unconstrainedMinimizer();
  const int n = setup.order() + 1;
  Eigen::MatrixXd f(3, n);
  double quad = 0.0, exactQuad = 0.0;
  ForceEvaluator ev(in, setup.forceSpline(x));
  ForceSample s;
  for (const auto& iv : setup.intervals()) {
    // composite Simpson, 400 panels: error ~ h^5 f'''' / 400^4, far below the tolerance
    const int panels = 400;
    for (int i = 0; i <= panels; ++i) {
      const double tau = -iv.h + 2.0 * iv.h * i / panels;
      const double wgt = (i == 0 || i == panels) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      double sq = 0.0;
      for (const auto& pm : iv.points) {
        setup.worldForceCoefficients(iv, pm, x, f);
        for (int a = 0; a < 3; ++a) sq += std::pow(polyAt(f, a, tau), 2);
      }
      quad += wgt * sq * (2.0 * iv.h / panels) / 3.0;
      ev.evaluate(iv.t_mid + tau, s);
      double ex = 0.0;
      for (const auto& p : s.points) ex += p.force.squaredNorm();
      exactQuad += wgt * ex * (2.0 * iv.h / panels) / 3.0;
    }
  }
  const double c = setup.cost(x);
  EXPECT_NEAR(c, quad, 1e-10 * quad);
  // and the Taylor model's integral is close to the exact functions' integral
  std::cout << "[ cost ] exact-integral-of-Taylor-model " << c << " quadrature-of-exact-f " << exactQuad
            << " rel.diff " << std::abs(c - exactQuad) / exactQuad << "\n";
  EXPECT_NEAR(c, exactQuad, 1e-6 * exactQuad);
  // The unconstrained minimizer is a minimizer: the cost grows along random directions.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd d(x.size());
    for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = g(rng);
    EXPECT_GT(setup.cost(x + 1e-3 * d), c);
    EXPECT_GT(setup.cost(x - 1e-3 * d), c);
  }
}

class ForceTaylorAccuracy : public ::testing::TestWithParam<bool> {};

TEST_P(ForceTaylorAccuracy, TaylorModelsMatchExactFunctions) {
  TestMotionOptions o;
  o.single_support = GetParam();
  o.motion_control_points = 16;  // 11 motion spans of 0.2 s
  ForceOptimizationInput in = makeInput(hrp2Spec(), o);
  in.settings.force_control_points = 14;  // 11 spans: aligned, intervals of 0.2 s as in the paper
  in.settings.constraint_margin = 0.0;    // the functions themselves (the margin shift is tested below)
  const ForceProblemSetup setup(in);
  ASSERT_EQ(setup.intervals().size(), 11u);
  const Eigen::VectorXd x = setup.unconstrainedMinimizer();
  ForceEvaluator ev(in, setup.forceSpline(x));
  const int n = setup.order() + 1;
  Eigen::MatrixXd f(3, n);
  std::vector<double> cn(n), cc(n);
  ForceSample s;
  const double W = setup.referenceForce();
  double maxForce = 0, maxNormal = 0, maxCone = 0, maxWrench = 0;
  for (const auto& iv : setup.intervals()) {
    for (int i = 0; i <= 40; ++i) {
      const double tau = -iv.h + 2.0 * iv.h * i / 40;
      ev.evaluate(iv.t_mid + tau, s);
      for (int r = 0; r < 6; ++r) maxWrench = std::max(maxWrench, std::abs(polyAt(iv.wrench, r, tau) - s.wrench_df(r)));
      for (const auto& pm : iv.points) {
        // the sample's points are in set order; find this parametrization point by name/index
        const int surf = setup.surfaceOfPoint(pm.point);
        const std::string& name = in.contacts.surface(surf).name;
        const PointSample* ps = nullptr;
        for (const auto& p : s.points)
          if (p.contact == name && p.index == setup.indexInSurface(pm.point)) ps = &p;
        ASSERT_NE(ps, nullptr);
        setup.worldForceCoefficients(iv, pm, x, f);
        for (int a = 0; a < 3; ++a) maxForce = std::max(maxForce, std::abs(polyAt(f, a, tau) - ps->force(a)));
        setup.functionCoefficients(iv, pm, FrictionFunction::Normal, x, cn.data());
        setup.functionCoefficients(iv, pm, FrictionFunction::Cone, x, cc.data());
        const double gn = ps->normal_inward.dot(ps->force);
        const double mu = setup.mu(pm.point);
        const double gc = mu * mu * gn * gn - (ps->force - gn * ps->normal_inward).squaredNorm();
        maxNormal = std::max(maxNormal, std::abs(poly::evaluate(cn, tau) - gn));
        maxCone = std::max(maxCone, std::abs(poly::evaluate(cc, tau) - gc));
      }
    }
  }
  std::cout << "[ taylor ] K = " << setup.order() << ", intervals of " << 2 * setup.intervals()[0].h
            << " s: max |d_f~ - d_f| = " << maxWrench << ", max |f~ - f| = " << maxForce
            << " N, max |g~_n - g_n| = " << maxNormal << " N, max |g~_c - g_c| = " << maxCone
            << " N^2 (relative to W = " << W << " N: " << maxForce / W << ", cone " << maxCone / (W * W) << ")\n";
  EXPECT_LT(maxForce / W, 1e-5);
  EXPECT_LT(maxCone / (W * W), 1e-5);
}

// The constraint margin delta shifts u_n by delta / mu in every function: the normal function
// drops by delta / mu, and the cone's Taylor model becomes that of (mu u_n - delta)^2 - |u_t|^2.
TEST(ForceConstraintMargin, ShiftsTheNormalForceByDeltaOverMu) {
  ForceOptimizationInput in = makeInput(hrp2Spec(), TestMotionOptions{});
  in.settings.constraint_margin = 0.0;
  const ForceProblemSetup plain(in);
  in.settings.constraint_margin = 0.25;
  const ForceProblemSetup shifted(in);
  const Eigen::VectorXd x = plain.unconstrainedMinimizer();
  const int n = plain.order() + 1;
  std::vector<double> a(n), b(n), ca(n), cb(n);
  Eigen::MatrixXd u(3, n);
  const auto& iv0 = plain.intervals()[3];
  const auto& iv1 = shifted.intervals()[3];
  for (std::size_t p = 0; p < iv0.points.size(); ++p) {
    const double mu = plain.mu(static_cast<int>(p));
    plain.functionCoefficients(iv0, iv0.points[p], FrictionFunction::Normal, x, a.data());
    shifted.functionCoefficients(iv1, iv1.points[p], FrictionFunction::Normal, x, b.data());
    EXPECT_NEAR(a[0] - b[0], 0.25 / mu, 1e-12);
    for (int m = 1; m < n; ++m) EXPECT_EQ(a[m], b[m]);
    // cone: recompute from the unshifted coefficients with u_n - delta / mu
    plain.localForceCoefficients(iv0, iv0.points[p], x, u);
    u(2, 0) -= 0.25 / mu;
    shifted.functionCoefficients(iv1, iv1.points[p], FrictionFunction::Cone, x, cb.data());
    for (int m = 0; m < n; ++m) {
      double s = 0.0;
      for (int i = 0; i <= m; ++i) s += mu * mu * u(2, i) * u(2, m - i) - u(0, i) * u(0, m - i) - u(1, i) * u(1, m - i);
      EXPECT_NEAR(cb[m], s, 1e-9 * (1.0 + std::abs(s)));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DoubleAndSingleSupport, ForceTaylorAccuracy, ::testing::Values(false, true));

// One expansion of the motion serves problems that differ only in friction coefficients and
// formulation (the studies' reuse): the solve and its dense check on a shared expansion agree
// exactly with those on a freshly computed one, and an expansion whose motion, geometry or
// discretization differs is not used (recomputed, same result as without it).
TEST(ForceExpansion, SharedAcrossFrictionAndFormulationRecomputedOtherwise) {
  const ForceOptimizationInput base = makeInput(hrp2Spec(), TestMotionOptions{});
  const auto expansion = std::make_shared<const ForceExpansion>(base);
  EXPECT_TRUE(expansion->serves(base));

  ForceOptimizationInput other = base;  // another mu and formulation: the same motion
  std::vector<ContactSurface> surfaces = other.contacts.surfaces();
  for (ContactSurface& s : surfaces) s.mu = 0.0151;
  other.contacts = ContactSet(std::move(surfaces), other.contacts.root().name, "mu = 0.0151");
  for (const ConstraintFormulation f : {ConstraintFormulation::ContinuousMin, ConstraintFormulation::Sampled}) {
    other.settings.formulation = f;
    other.expansion = nullptr;
    const ForceOptimizationResult fresh = optimizeForces(other);
    other.expansion = expansion;
    EXPECT_TRUE(expansion->serves(other));
    const ForceOptimizationResult shared = optimizeForces(other);
    EXPECT_EQ(shared.expansion, expansion);  // reused, not recomputed
    EXPECT_NE(fresh.expansion, expansion);
    ASSERT_EQ(fresh.solver.status, shared.solver.status);
    EXPECT_EQ(fresh.solver.objective, shared.solver.objective);
    EXPECT_EQ(fresh.solver.x, shared.solver.x);
    ForceEvaluator evaluator(other, shared.force_spline);
    const std::vector<double> times{0.0, 0.7, 1.3, 2.2};
    other.expansion = nullptr;
    ForceOptimizationResult without = fresh;
    without.expansion = nullptr;
    const DenseCheck a = denseCheck(evaluator, other, without, times);
    const DenseCheck b = denseCheck(evaluator, other, shared, times);
    EXPECT_EQ(a.samples, b.samples);  // the same Taylor-model critical points
    EXPECT_EQ(a.min_cone_margin, b.min_cone_margin);
  }

  // What the expansion depends on: a changed motion, sole geometry or interval length is not served.
  ForceOptimizationInput moved = base;
  moved.motion = BSpline(base.motion.degree(), base.motion.knots(), base.motion.controlPoints() * 1.001);
  EXPECT_FALSE(expansion->serves(moved));
  ForceOptimizationInput scaled = base;
  scaled.contacts = base.contacts.scaled(0.9);
  EXPECT_FALSE(expansion->serves(scaled));
  ForceOptimizationInput finer = base;
  finer.settings.max_interval_length = 0.05;
  EXPECT_FALSE(expansion->serves(finer));
  finer.expansion = expansion;
  const ForceProblemSetup recomputed(finer);
  EXPECT_NE(recomputed.expansion(), expansion);
  EXPECT_GT(recomputed.intervals().size(), expansion->intervals().size());
}
