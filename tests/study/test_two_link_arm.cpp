// Sec. II two-link example: derivatives against finite differences, and the three outcomes
// checked densely (exact trigonometry, independent of the Taylor models the constraints use).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/nlp/derivative_check.hpp"
#include "contacto/study/two_link_arm.hpp"

namespace contacto::study {
namespace {

// A non-constant, non-symmetric iterate near the start.
Eigen::VectorXd wiggle(const nlp::Problem& p) {
  Eigen::VectorXd x = p.initialValues();
  for (Eigen::Index i = 1; i < x.size(); ++i) x[i] += 0.05 * std::sin(1.7 * i) + 0.01 * i;
  return x;
}

// Gradient and Jacobian for every variant and formulation; the Hessian where it is exact (sampled
// and hull: fixed evaluation weights; the continuous formulations omit the moving-minimizer term,
// see constraints/formulation.hpp).
TEST(TwoLinkArm, DerivativesMatchFiniteDifferences) {
  using constraints::FormulationKind;
  struct Case {
    TwoLinkVariant variant;
    FormulationKind kind;
    bool exact_hessian;
  };
  for (const Case& c : {Case{TwoLinkVariant::BothJointsTaylorEquality, FormulationKind::Hull, true},
                        Case{TwoLinkVariant::BothJointsBand, FormulationKind::Hull, true},
                        Case{TwoLinkVariant::BothJointsBand, FormulationKind::Sampled, true},
                        Case{TwoLinkVariant::BothJointsBand, FormulationKind::ContinuousMin, false},
                        Case{TwoLinkVariant::BothJointsBand, FormulationKind::ContinuousCritical, false},
                        Case{TwoLinkVariant::Eliminated, FormulationKind::ContinuousMin, false},
                        Case{TwoLinkVariant::Eliminated, FormulationKind::Hull, true}}) {
    TwoLinkSettings s;
    s.variant = c.variant;
    s.formulation = c.kind;
    s.band = 1e-3;
    nlp::Problem p;
    buildTwoLinkProblem(s, p);
    const Eigen::VectorXd x = wiggle(p);
    const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(p.numConstraints(), 0.3, 1.1);
    const nlp::DerivativeCheckResult r = nlp::checkDerivatives(p, x, lambda);
    SCOPED_TRACE(std::string(toString(c.variant)) + " / " + std::string(constraints::toString(c.kind)));
    EXPECT_LT(r.gradient.max_abs, 1e-6);
    EXPECT_LT(r.jacobian.max_abs, 1e-6);
    EXPECT_TRUE(r.hessian_checked);
    if (c.exact_hessian) {
      EXPECT_LT(r.hessian.max_abs, 1e-5);
    }
  }
}

// Sec. II, the paper's claim: both joints polynomial pieces and h = 0 held over every interval
// leave only constant motions. Stated as Taylor-coefficient equalities, there are more equations
// than unknowns and IPOPT refuses the problem outright.
TEST(TwoLinkArm, TaylorCoefficientEqualitiesOverdetermine) {
  TwoLinkSettings s;
  s.variant = TwoLinkVariant::BothJointsTaylorEquality;
  const TwoLinkResult r = solveTwoLinkArm(s);
  EXPECT_GT(r.equalities, r.variables);
  EXPECT_FALSE(nlp::isSolved(r.status));
}

// The same equality as inequalities (every Bernstein coefficient of h~ in [0, 0]): IPOPT solves
// it, and the motion it finds stays (nearly) constant: the target is not reached.
TEST(TwoLinkArm, EqualityOverIntervalsGivesConstantMotion) {
  TwoLinkSettings s;
  s.variant = TwoLinkVariant::BothJointsBand;
  s.formulation = constraints::FormulationKind::Hull;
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
  s.formulation = constraints::FormulationKind::ContinuousMin;
  const TwoLinkResult r = solveTwoLinkArm(s);
  ASSERT_TRUE(nlp::isSolved(r.status)) << r.message;
  EXPECT_LT(r.target_error, 1e-3);
  EXPECT_LT(r.max_abs_h, 1e-12);
  EXPECT_GE(r.min_q1_margin, 0.0);
  EXPECT_GT(r.max_excursion, 0.2);
}

// The eps band (1e-4) with both joints B-splines moves, and holds densely up to the Taylor
// truncation of h on an interval (K = 5): measured 1.02e-4 on this motion.
TEST(TwoLinkArm, BandMovesAndHoldsDensely) {
  TwoLinkSettings s;
  s.variant = TwoLinkVariant::BothJointsBand;
  s.formulation = constraints::FormulationKind::Hull;
  s.band = 1e-4;
  const TwoLinkResult r = solveTwoLinkArm(s);
  ASSERT_TRUE(nlp::isSolved(r.status)) << r.message;
  EXPECT_LT(r.target_error, 1e-3);
  EXPECT_GT(r.max_excursion, 0.2);
  EXPECT_LE(r.max_abs_h, 1e-4 + 5e-6);
  // The sampled band (3 points per interval) also moves, but is violated between its samples.
  s.formulation = constraints::FormulationKind::Sampled;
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
