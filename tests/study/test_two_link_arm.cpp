// Sec. II two-link example: derivatives against finite differences, and the three outcomes
// checked densely (exact trigonometry, independent of the Taylor models the constraints use).
#include <cmath>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/nlp/derivative_check.hpp"
#include "contacto/sip/interval_constraints.hpp"
#include "contacto/study/two_link_arm.hpp"

namespace contacto::study {
namespace {

// A non-constant, non-symmetric iterate near the start.
Eigen::VectorXd wiggle(const nlp::Problem& p) {
  Eigen::VectorXd x = p.initialValues();
  for (Eigen::Index i = 1; i < x.size(); ++i) x[i] += 0.05 * std::sin(1.7 * i) + 0.01 * i;
  return x;
}

// Gradient, Jacobian and Hessian for every variant and formulation against central differences.
// The Hessian is exact for sampled and hull (fixed evaluation points) and for continuous-min with
// the critical-point term; continuous-critical's rows at real parts of complex roots of g~' move
// in a way the term does not cover, so its Hessian is checked with the rows' tau frozen (the
// Jacobian, with tau free, is exact for all).
TEST(TwoLinkArm, DerivativesMatchFiniteDifferences) {
  struct Case {
    TwoLinkVariant variant;
    ConstraintFormulation kind;
    bool freeze_for_hessian;
  };
  int hessians = 0;
  for (const Case& c : {Case{TwoLinkVariant::BothJointsTaylorEquality, ConstraintFormulation::Hull, false},
                        Case{TwoLinkVariant::BothJointsBand, ConstraintFormulation::Hull, false},
                        Case{TwoLinkVariant::BothJointsBand, ConstraintFormulation::Sampled, false},
                        Case{TwoLinkVariant::BothJointsBand, ConstraintFormulation::ContinuousMin, false},
                        Case{TwoLinkVariant::BothJointsBand, ConstraintFormulation::ContinuousCritical, true},
                        Case{TwoLinkVariant::Eliminated, ConstraintFormulation::ContinuousMin, false},
                        Case{TwoLinkVariant::Eliminated, ConstraintFormulation::Hull, false}}) {
    TwoLinkSettings s;
    s.variant = c.variant;
    s.formulation = c.kind;
    s.band = 1e-3;
    s.critical_point_hessian = true;
    nlp::Problem p;
    buildTwoLinkProblem(s, p);
    const Eigen::VectorXd x = wiggle(p);
    const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(p.numConstraints(), 0.3, 1.1);
    SCOPED_TRACE(std::string(toString(c.variant)) + " / " + toString(c.kind));
    const nlp::DerivativeCheckResult r = nlp::checkDerivatives(p, x, lambda);
    EXPECT_LT(r.gradient.max_abs, 1e-6);
    EXPECT_LT(r.jacobian.max_abs, 1e-6);
    ASSERT_TRUE(r.hessian_checked);
    if (!c.freeze_for_hessian) {
      EXPECT_LT(r.hessian.max_abs, 1e-5) << "row " << r.hessian.worst_row << " col " << r.hessian.worst_col;
      ++hessians;
      continue;
    }
    auto* rows = dynamic_cast<sip::IntervalConstraintSet*>(&p.constraintSet(0));
    ASSERT_NE(rows, nullptr);
    p.setVariables(x);
    rows->freezeWeights(true);
    const nlp::DerivativeCheckResult frozen = nlp::checkDerivatives(p, x, lambda);
    EXPECT_LT(frozen.hessian.max_abs, 1e-5) << "row " << frozen.hessian.worst_row << " col " << frozen.hessian.worst_col;
    ++hessians;
  }
  EXPECT_EQ(hessians, 7);
}

// The Hessian the solves use (no critical-point term) misses the moving minimizer's curvature at
// continuous-min's interior minima: the term is what makes it exact (else the check above would
// prove nothing about it).
TEST(TwoLinkArm, CriticalPointTermIsWhatMakesTheContinuousMinHessianExact) {
  TwoLinkSettings s;
  s.variant = TwoLinkVariant::BothJointsBand;
  s.formulation = ConstraintFormulation::ContinuousMin;
  s.band = 1e-3;
  nlp::Problem p;
  buildTwoLinkProblem(s, p);
  const Eigen::VectorXd x = wiggle(p);
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(p.numConstraints(), 0.3, 1.1);
  const nlp::DerivativeCheckResult r = nlp::checkDerivatives(p, x, lambda);
  std::cout << "[ two-link ] continuous-min Hessian without the critical-point term: max error "
            << r.hessian.max_abs << "\n";
  EXPECT_GT(r.hessian.max_abs, 0.1);  // measured 4.7
}

// Sec. II, the paper's claim: both joints polynomial pieces and h = 0 held over every interval
// leave only constant motions. Stated as Taylor-coefficient equalities, there are more equations
// than unknowns and IPOPT refuses the problem outright.
TEST(TwoLinkArm, TaylorCoefficientEqualitiesOverdetermine) {
  TwoLinkSettings s;
  s.variant = TwoLinkVariant::BothJointsTaylorEquality;
  const TwoLinkResult r = solveTwoLinkArm(s);
  EXPECT_GT(r.equalities, r.variables);
  EXPECT_EQ(r.status, nlp::SolverStatus::Error);
  EXPECT_EQ(r.message, "Not_Enough_Degrees_Of_Freedom");
  EXPECT_EQ(r.iterations, 0);
}

// The same equality as inequalities (every Bernstein coefficient of h~ in [0, 0]): IPOPT solves
// it, and the motion it finds stays (nearly) constant: the target is not reached.
TEST(TwoLinkArm, EqualityOverIntervalsGivesConstantMotion) {
  TwoLinkSettings s;
  s.variant = TwoLinkVariant::BothJointsBand;
  s.formulation = ConstraintFormulation::Hull;
  s.band = 0.0;
  const TwoLinkResult r = solveTwoLinkArm(s);
  EXPECT_TRUE(nlp::isSolved(r.status)) << r.message;
  EXPECT_LT(r.max_abs_h, 1e-7);                      // the equality does hold densely
  EXPECT_LT(std::abs(r.y_end - r.y_start), 0.1 * s.rise);  // < 10 % of the asked rise
  EXPECT_LT(r.max_excursion, 0.05);                  // rad: vs 0.31 rad for the moving solutions
}

// Eliminating q2 = acos(1 - cos q1) lets it move: target reached, h = 0 to rounding, |q1| <= pi/2.
TEST(TwoLinkArm, EliminationMoves) {
  TwoLinkSettings s;
  s.variant = TwoLinkVariant::Eliminated;
  s.formulation = ConstraintFormulation::ContinuousMin;
  const TwoLinkResult r = solveTwoLinkArm(s);
  ASSERT_TRUE(nlp::isSolved(r.status)) << r.message;
  EXPECT_LT(r.target_error, 1e-3);
  // h = 0 holds by construction here; what the constraints must hold is |q1| <= pi/2, densely.
  EXPECT_GE(r.min_q1_margin, 0.0);
  EXPECT_GT(r.max_excursion, 0.2);
  std::cout << "[ two-link eliminated ] min pi/2 - |q1| = " << r.min_q1_margin << " rad, max excursion "
            << r.max_excursion << " rad\n";
}

// The eps band (1e-4) with both joints B-splines moves, and holds densely up to the Taylor
// truncation of h on an interval (K = 5): measured 1.02e-4 on this motion.
TEST(TwoLinkArm, BandMovesAndHoldsDensely) {
  TwoLinkSettings s;
  s.variant = TwoLinkVariant::BothJointsBand;
  s.formulation = ConstraintFormulation::Hull;
  s.band = 1e-4;
  const TwoLinkResult r = solveTwoLinkArm(s);
  ASSERT_TRUE(nlp::isSolved(r.status)) << r.message;
  EXPECT_LT(r.target_error, 1e-3);
  EXPECT_GT(r.max_excursion, 0.2);
  EXPECT_LE(r.max_abs_h, 1e-4 + 5e-6);
  // The sampled band (3 points per interval) also moves, but is violated between its samples.
  s.formulation = ConstraintFormulation::Sampled;
  s.samples = 3;
  const TwoLinkResult sampled = solveTwoLinkArm(s);
  ASSERT_TRUE(nlp::isSolved(sampled.status)) << sampled.message;
  EXPECT_LT(sampled.target_error, 1e-3);
  EXPECT_GT(sampled.max_abs_h, 1.2e-4);
}

TEST(TwoLinkArm, BadSettingsThrowInputError) {
  TwoLinkSettings s;
  s.intervals = 0;
  EXPECT_THROW(solveTwoLinkArm(s), InputError);
  s = TwoLinkSettings{};
  s.q1_start = 2.0;
  EXPECT_THROW(solveTwoLinkArm(s), InputError);
  s = TwoLinkSettings{};
  s.band = -1.0;
  EXPECT_THROW(solveTwoLinkArm(s), InputError);
}

}  // namespace
}  // namespace contacto::study
