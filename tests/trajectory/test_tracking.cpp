// Tracking terms of the trajectory problem (tracking.hpp): the reference cost w_ref int |q - q_ref|^2
// and the pose-goal rows, as components of the round's NLP:
//  - first derivatives (and the reference cost's exact Hessian) against central differences;
//  - values against independent evaluations: the cost by Gauss–Legendre quadrature of the
//    real-time splines (20 nodes per knot span of the union of both splines' knots), the rows by
//    framePoseGoal (goals.hpp, tested on its own);
//  - the rows registered by the round's problem (TrajectorySubproblem::assemble) with the bounds
//    of the tolerances; bad settings are InputErrors naming the goal.
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>

#include <gtest/gtest.h>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/core/error.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/nlp/derivative_check.hpp"
#include "contacto/nlp/problem.hpp"
#include "contacto/spline/gauss_legendre.hpp"
#include "contacto/trajectory/goals.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"
#include "testing/data.hpp"
#include "testing/standing_robot.hpp"

using namespace contacto;

namespace {

// HRP-2 standing in half-sitting (tests/testing/standing_robot.hpp).
struct Hrp2 : contacto::testing::StandingRobot {
  Hrp2() : StandingRobot("hrp2") {}
};

/// A reference on its own knots (degree 3, 7 control points), away from q0.
BSpline referenceMotion(const Eigen::VectorXd& q0) {
  const int n = 7;
  Eigen::MatrixXd P(q0.size(), n);
  for (int i = 0; i < n; ++i)
    for (Eigen::Index c = 0; c < q0.size(); ++c) P(c, i) = q0[c] + 0.1 * std::sin(0.9 * i + 0.4 * static_cast<double>(c));
  return BSpline(3, BSpline::clampedUniformKnots(3, n, 0.0, 1.0), P);
}

TrajectorySettings trackingSettings(const Hrp2& robot) {
  TrajectorySettings s;
  s.intervals = 3;
  s.duration = 1.7;
  s.tracking.weight_reference = 2.5;
  s.tracking.reference = referenceMotion(robot.q0);
  PoseGoal hand;  // a point of the left wrist, with its orientation, mid-motion
  hand.link = "LARM_LINK6";
  hand.point = Eigen::Vector3d(0.02, -0.01, -0.1);
  hand.s = 0.55;
  hand.position = Eigen::Vector3d(0.3, 0.25, 0.9);
  hand.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  hand.position_tolerance = 2e-3;
  hand.orientation_tolerance = 0.05;
  PoseGoal chest;  // position only, at the end
  chest.link = "CHEST_LINK1";
  chest.s = 1.0;
  chest.position = Eigen::Vector3d(0.0, 0.1, 1.0);
  s.tracking.poses = {hand, chest};
  return s;
}

/// A point near the start with every joint control point moved.
Eigen::VectorXd perturbed(const TrajectoryEvaluation& e) {
  Eigen::VectorXd x = e.initialPoint();
  for (Eigen::Index i = 0; i < e.setup().jointVariables(); ++i) x[i] += 0.05 * std::sin(1.3 * static_cast<double>(i) + 0.2);
  return x;
}

/// The round's variables and only the tracking components.
std::unique_ptr<nlp::Problem> trackingProblem(TrajectoryEvaluation& e, const Eigen::VectorXd& x) {
  auto problem = std::make_unique<nlp::Problem>();
  const Eigen::Index nQ = e.setup().jointVariables(), nF = e.setup().forceVariables();
  const double inf = std::numeric_limits<double>::infinity();
  problem->addVariableSet(nlp::VariableSet("C_q", Eigen::VectorXd::Constant(nQ, -inf), Eigen::VectorXd::Constant(nQ, inf), x.head(nQ)));
  problem->addVariableSet(nlp::VariableSet("C_f", Eigen::VectorXd::Constant(nF, -inf), Eigen::VectorXd::Constant(nF, inf),
                                           x.segment(nQ, nF)));
  addTrackingComponents(*problem, e);
  problem->finalize();
  return problem;
}

}  // namespace

TEST(Tracking, DerivativesMatchCentralDifferences) {
  const Hrp2 robot;
  const auto setup = robot.setup(trackingSettings(robot));
  TrajectoryEvaluation e(setup);
  const Eigen::VectorXd x = perturbed(e);
  auto problem = trackingProblem(e, x);
  ASSERT_EQ(problem->numConstraints(), 9);  // 6 + 3 pose rows
  // lambda = 0: the Hessian check sees the cost only (the pose rows' curvature is neglected by design).
  const nlp::DerivativeCheckResult r = nlp::checkDerivatives(*problem, x, Eigen::VectorXd::Zero(9), 1.0, 1e-6);
  std::printf("tracking: jacobian abs %.3g rel %.3g, gradient abs %.3g rel %.3g, hessian abs %.3g rel %.3g (checked %d)\n",
              r.jacobian.max_abs, r.jacobian.max_rel, r.gradient.max_abs, r.gradient.max_rel, r.hessian.max_abs,
              r.hessian.max_rel, r.hessian_checked);
  EXPECT_LT(r.jacobian.max_rel, 1e-6);
  EXPECT_LT(r.gradient.max_rel, 1e-6);
  ASSERT_TRUE(r.hessian_checked);
  EXPECT_LT(r.hessian.max_rel, 1e-6);
}

TEST(Tracking, ValuesMatchIndependentEvaluations) {
  const Hrp2 robot;
  const TrajectorySettings settings = trackingSettings(robot);
  const auto setup = robot.setup(settings);
  TrajectoryEvaluation e(setup);
  const Eigen::VectorXd x = perturbed(e);
  auto problem = trackingProblem(e, x);
  problem->setVariables(x);
  // The cost by quadrature of w int_0^T |Q(t / T) - R(t / T)|^2 dt on the union of both knot sets.
  const BSpline& Q = e.jointSpline();
  const BSpline& R = *settings.tracking.reference;
  std::set<double> breaks(Q.breakpoints().begin(), Q.breakpoints().end());
  breaks.insert(R.breakpoints().begin(), R.breakpoints().end());
  Eigen::VectorXd nodes, weights;
  gaussLegendre(20, nodes, weights);
  double integral = 0.0;
  for (auto it = breaks.begin(); std::next(it) != breaks.end(); ++it) {
    const double a = *it, b = *std::next(it), h = 0.5 * (b - a);
    for (Eigen::Index g = 0; g < nodes.size(); ++g) {
      const double s = a + h + h * nodes[g];
      integral += weights[g] * h * settings.duration * (Q.evaluate(s) - R.evaluate(s)).squaredNorm();
    }
  }
  const double expected = settings.tracking.weight_reference * integral;
  const double value = problem->objective();
  std::printf("reference cost %.12g, quadrature %.12g\n", value, expected);
  EXPECT_NEAR(value, expected, 1e-10 * expected);
  // The rows against framePoseGoal.
  Eigen::VectorXd g(problem->numConstraints());
  problem->constraints(g);
  const Eigen::VectorXd hand = poseGoalError(e, settings.tracking.poses[0]);
  const Eigen::VectorXd chest = poseGoalError(e, settings.tracking.poses[1]);
  ASSERT_EQ(hand.size(), 6);
  ASSERT_EQ(chest.size(), 3);
  EXPECT_LT((g.head(6) - hand).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((g.tail(3) - chest).cwiseAbs().maxCoeff(), 1e-12);
  // The bounds are the tolerances.
  EXPECT_DOUBLE_EQ(problem->constraintUpper()[0], 2e-3);
  EXPECT_DOUBLE_EQ(problem->constraintLower()[4], -0.05);
}

TEST(Tracking, TheRoundsProblemHoldsTheTrackingTerms) {
  const Hrp2 robot;
  TrajectorySettings with = trackingSettings(robot), without = with;
  without.tracking = TrackingSettings{};
  const auto a = robot.setup(with), b = robot.setup(without);
  TrajectoryEvaluation ea(a), eb(b);
  const Eigen::VectorXd x = perturbed(ea);
  // The same rows in both (the drift family, one initial cut per slot), the tracking terms in one.
  const auto fa = makeTrajectoryFamilies(ea), fb = makeTrajectoryFamilies(eb);
  auto drift = [](const auto& families) {  // the exact limit families follow it: find it by kind
    for (const auto& f : families)
      if (f->kind() == TrajectoryFamilyKind::Drift) return f.get();
    return static_cast<decltype(families.front().get())>(nullptr);
  };
  const auto* da = drift(fa);
  const auto* db = drift(fb);
  ASSERT_NE(da, nullptr);
  ASSERT_NE(db, nullptr);
  TrajectorySubproblem sa(ea, {da}), sb(eb, {db});
  sip::CutSet cuts({da->slotCount()});
  std::vector<sip::Cut> initial;
  da->initialCuts(x, initial);
  for (std::size_t slot = 0; slot < initial.size(); ++slot) cuts.add(0, slot, initial[slot], da->halfWidth(slot));
  nlp::Problem& pa = sa.assemble(cuts, x);
  nlp::Problem& pb = sb.assemble(cuts, x);
  EXPECT_EQ(pa.numConstraints(), pb.numConstraints() + 9);
  pa.setVariables(x);
  pb.setVariables(x);
  auto only = trackingProblem(ea, x);
  only->setVariables(x);
  EXPECT_NEAR(pa.objective() - pb.objective(), only->objective(), 1e-9 * only->objective());
}

TEST(Tracking, BadSettingsAreInputErrors) {
  const Hrp2 robot;
  const auto expectError = [&](const TrajectorySettings& s, const std::string& fragment) {
    try {
      robot.setup(s);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  TrajectorySettings s = trackingSettings(robot);
  s.tracking.poses[1].link = "NO_SUCH_LINK";
  expectError(s, "goals.poses[1].link: no link 'NO_SUCH_LINK'");
  s = trackingSettings(robot);
  s.tracking.poses[0].s = 1.5;
  expectError(s, "goals.poses[0].time");
  s = trackingSettings(robot);
  s.tracking.reference = BSpline(1, {0.0, 0.0, 2.0, 2.0}, robot.q0.replicate(1, 2));
  expectError(s, "reference: expected a motion in normalized time on [0, 1]");
}
