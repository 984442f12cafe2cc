// The duration T as a variable of the trajectory NLP (free_duration.hpp):
//  - the T column of every row kind (friction, torque, velocity exact and hull; drift, positions,
//    rest and CoM goal do not depend on T) and of every cost term (effort, jerk, reference,
//    w_T T) against central differences, with the other columns;
//  - a closed form: with only T-independent constraints active, the jerk cost is
//    w_j T^-5 q(P) and the optimal shape P* does not depend on T, so J(T) = w_j q* T^-5 + w_T T is
//    minimized at T* = (5 w_j q* / w_T)^(1/6); q* from a separate fixed-duration solve;
//  - the drift rows hold (1 - drift_margin) eps on the Taylor model: at q0 held still each row is
//    exactly 1 - drift_margin; the torque rows (1 - torque_margin) of the limit;
//  - bad duration settings are InputErrors.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/core/error.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/nlp/derivative_check.hpp"
#include "contacto/trajectory/free_duration.hpp"
#include "contacto/trajectory/spline_costs.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"
#include "testing/data.hpp"
#include "testing/standing_robot.hpp"

using namespace contacto;

namespace {

// HRP-2 standing in half-sitting (tests/testing/standing_robot.hpp).
struct Hrp2 : contacto::testing::StandingRobot {
  Hrp2() : StandingRobot("hrp2") {}
};

TrajectorySettings freeSquat() {
  TrajectorySettings s;
  s.intervals = 3;
  s.duration = 1.9;
  s.duration_free = true;
  s.duration_min = 0.5;
  s.duration_max = 4.0;
  s.com_offset = Eigen::Vector3d(0, 0, -0.10);
  s.weight_torque = 0.1;
  s.weight_jerk = 1e-3;
  s.weight_duration = 0.3;
  s.tracking.weight_reference = 0.5;  // the posture held still (normalized time)
  s.limits.velocity_scale = 0.05;     // velocity rows near their limit: the T-derivative matters
  return s;
}

Eigen::VectorXd perturbed(const TrajectoryEvaluation& e) {
  Eigen::VectorXd x = e.initialPoint();
  const Eigen::Index nQ = e.setup().jointVariables();
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) x[i] += (i < nQ ? 0.02 : 0.05) * std::sin(1.7 * static_cast<double>(i) + 0.3);
  x[x.size() - 1] = 1.7;  // T
  return x;
}

}  // namespace

TEST(FreeDuration, EveryRowKindAndCostTermHasItsExactDurationDerivative) {
  const Hrp2 robot;
  for (TrajectoryLimitMethod method : {TrajectoryLimitMethod::Exact, TrajectoryLimitMethod::ConvexHull}) {
    TrajectorySettings s = freeSquat();
    s.limit_method = method;
    const auto setup = robot.setup(s);
    TrajectoryEvaluation e(setup);
    const auto families = makeTrajectoryFamilies(e);
    const Eigen::VectorXd x = perturbed(e);
    ASSERT_EQ(x.size(), setup->jointVariables() + setup->forceVariables() + 1);
    const Eigen::Index t = x.size() - 1;
    for (const auto& family : families) {
      // hull: the velocity rows are the fixed VelocityRows of every round; one family suffices there.
      if (method == TrajectoryLimitMethod::ConvexHull && family->kind() != TrajectoryFamilyKind::Drift) continue;
      sip::CutSet cuts({family->slotCount()});
      for (std::size_t slot = 0; slot < family->slotCount(); ++slot) {
        const double h = family->halfWidth(slot);
        cuts.add(0, slot, sip::Cut{-0.7 * h, 0.4}, h);
        cuts.add(0, slot, sip::Cut{0.45 * h, -2.0}, h);
      }
      // The rows' T derivative on its own: central differences of the row values in T.
      double worst = 0.0, largest = 0.0;
      const double step = 1e-6;
      for (std::size_t slot = 0; slot < family->slotCount(); ++slot)
        for (const sip::Cut& cut : cuts.cuts(0, slot)) {
          const TrajectoryFamily::Slot& sl = family->slots()[slot];
          Eigen::VectorXd xp = x, xm = x;
          xp[t] += step, xm[t] -= step;
          double vp = 0.0, vm = 0.0;
          e.update(xp);
          family->rowValue(sl, cut, vp);
          e.update(xm);
          family->rowValue(sl, cut, vm);
          e.update(x);
          const double fd = (vp - vm) / (2 * step), an = family->rowDurationDerivative(sl, cut);
          worst = std::max(worst, std::abs(fd - an) / std::max(1.0, std::abs(fd)));
          largest = std::max(largest, std::abs(fd));
        }
      std::printf("%s: d row / dT max %.3g, error %.3g\n", std::string(family->name()).c_str(), largest, worst);
      EXPECT_LT(worst, 1e-6) << family->name();
      if (family->dependsOnDuration()) {
        EXPECT_GT(largest, 1e-2) << family->name();  // a real dependence, tested
      } else {
        EXPECT_LT(largest, 1e-9) << family->name();  // drift, positions: functions of Q(s) only
      }
      // The whole round's NLP (rows of this family, fixed rows, every cost term) in every column.
      TrajectorySubproblem sub(e, {family.get()});
      nlp::Problem& problem = sub.assemble(cuts, x);
      const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(problem.numConstraints());
      const nlp::DerivativeCheckResult r = nlp::checkDerivatives(problem, x, lambda, 1.0, 1e-6);
      std::printf("  %s NLP: jacobian rel %.3g (row %ld col %ld of %ld), gradient rel %.3g\n",
                  method == TrajectoryLimitMethod::Exact ? "exact" : "hull", r.jacobian.max_rel,
                  static_cast<long>(r.jacobian.worst_row), static_cast<long>(r.jacobian.worst_col),
                  static_cast<long>(x.size()), r.gradient.max_rel);
      EXPECT_LT(r.jacobian.max_rel, 1e-5) << family->name();
      EXPECT_LT(r.gradient.max_rel, 1e-5) << family->name();
    }
  }
}

TEST(FreeDuration, CostTermsHaveTheirExactDurationDerivative) {
  const Hrp2 robot;
  TrajectorySettings s = freeSquat();
  const auto setup = robot.setup(s);
  TrajectoryEvaluation e(setup);
  const Eigen::VectorXd x = perturbed(e);
  // Only T-independent cut rows (drift): the objective's T column, and its magnitude (every term contributes).
  const auto families = makeTrajectoryFamilies(e);
  const TrajectoryFamily* drift = nullptr;
  for (const auto& f : families)
    if (f->kind() == TrajectoryFamilyKind::Drift) drift = f.get();
  ASSERT_NE(drift, nullptr);
  sip::CutSet cuts({drift->slotCount()});
  for (std::size_t slot = 0; slot < drift->slotCount(); ++slot) cuts.add(0, slot, sip::Cut{0.0}, drift->halfWidth(slot));
  TrajectorySubproblem sub(e, {drift});
  nlp::Problem& problem = sub.assemble(cuts, x);
  const nlp::DerivativeCheckResult r =
      nlp::checkDerivatives(problem, x, Eigen::VectorXd::Ones(problem.numConstraints()), 1.0, 1e-6);
  EXPECT_LT(r.gradient.max_rel, 1e-6);
  Eigen::VectorXd g(x.size());
  problem.setVariables(x);
  problem.gradient(g);
  const double step = 1e-5;
  Eigen::VectorXd xp = x, xm = x;
  xp[x.size() - 1] += step, xm[x.size() - 1] -= step;
  problem.setVariables(xp);
  const double fp = problem.objective();
  problem.setVariables(xm);
  const double fm = problem.objective();
  const double fd = (fp - fm) / (2 * step);
  std::printf("dJ/dT analytic %.12g, central differences %.12g\n", g[x.size() - 1], fd);
  EXPECT_NEAR(g[x.size() - 1], fd, 1e-6 * std::max(1.0, std::abs(fd)));
  EXPECT_GT(std::abs(fd - s.weight_duration), 1e-2);  // beyond the linear term: the integrals' T
}

// Closed form: with the friction cones far from active (a slow squat, mu = 0.7) and no torque or
// velocity rows, every active constraint is independent of T, so the jerk-optimal shape P* is the
// same for every T and J(P*, T) = w_j q* T^-5 + w_T T: T* = (5 w_j q* / w_T)^(1/6).
TEST(FreeDuration, MinimumJerkPlusDurationMatchesTheClosedFormScaling) {
  const Hrp2 robot;
  TrajectorySettings s;
  s.intervals = 3;
  s.duration = 2.2;
  s.com_offset = Eigen::Vector3d(0, 0, -0.10);
  s.weight_force = 1e-3;  // keeps f~ determined; its T-dependence ~1e-5 of the terms below
  s.weight_torque = 0.0;
  s.weight_jerk = 1e-2;
  s.limits.torques = false;
  s.limits.velocities = false;
  s.solver.print_level = 0;
  s.solver.tolerance = 1e-7;
  s.solver.acceptable_tolerance = 1e-5;
  s.solver.mu_strategy = nlp::MuStrategy::Adaptive;
  const TrajectoryResult fixed = optimizeTrajectory(robot.setup(s));
  ASSERT_EQ(fixed.exchange.solver.status, nlp::SolverStatus::Solved) << fixed.exchange.solver.message;
  // q* = int_0^1 |Q_sss|^2 ds of the jerk-optimal shape (the solve's objective also holds w_f int |f|^2).
  const SplineQuadraticCost jerk = SplineQuadraticCost::jerk(*fixed.q, Eigen::VectorXd::Ones(robot.model.nq()));
  const double qStar = jerk.value(fixed.q->controlPoints(), 1.0);
  const double target = 1.6;
  s.duration_free = true;
  s.duration_min = 0.3;
  s.duration_max = 5.0;
  s.weight_duration = 5.0 * s.weight_jerk * qStar / std::pow(target, 6);
  if (std::getenv("CONTACTO_TEST_PRINT")) s.solver.print_level = 5;
  const TrajectoryResult free = optimizeTrajectory(robot.setup(s));
  ASSERT_EQ(free.exchange.solver.status, nlp::SolverStatus::Solved) << free.exchange.solver.message;
  const double qFree = jerk.value(free.q->controlPoints(), 1.0);
  const double shape = (free.q->controlPoints() - fixed.q->controlPoints()).cwiseAbs().maxCoeff();
  std::printf("q* = %.9g (free: %.9g), shapes differ by %.3g rad; T* closed form %.9g, optimized %.9g (%d + %d iterations)\n",
              qStar, qFree, shape, target, free.duration, fixed.exchange.solver.iterations, free.exchange.solver.iterations);
  // The force term's own T-dependence, d(w_f int |f|^2 dt)/dT ~ w_f = 1e-3 against w_T ~ 2.5, moves
  // T* by ~ 1e-3 / (6 w_T) relative: 1e-4.
  EXPECT_NEAR(free.duration, target, 3e-4 * target);
  EXPECT_NEAR(qFree, qStar, 1e-4 * qStar);  // the same shape in normalized time
  EXPECT_LT(shape, 1e-3);
}

TEST(FreeDuration, DriftAndTorqueRowsHoldTheMarginOnTheTaylorModel) {
  const Hrp2 robot;
  TrajectorySettings s = freeSquat();
  s.duration_free = false;
  s.weight_duration = 0.0;
  s.drift_margin = 1e-3;
  const auto setup = robot.setup(s);
  TrajectoryEvaluation e(setup);
  const auto families = makeTrajectoryFamilies(e);
  int rows = 0;
  for (const auto& f : families) {
    if (f->kind() != TrajectoryFamilyKind::Drift) continue;
    // q0 held still: the held points do not move, the row is 1 - margin exactly (both signs).
    for (const auto& slot : f->slots())
      for (double tau : {-0.1, 0.0, 0.13}) {
        double v = 0.0;
        f->rowValue(slot, sip::Cut{tau}, v);
        EXPECT_NEAR(v, 1.0 - s.drift_margin, 1e-10);  // p / eps ~ 1e3: rounding 1e-13
        ++rows;
      }
  }
  EXPECT_GT(rows, 0);
  // Torque rows: (1 - margin) -+ tau / limit, so the two signs of a slot sum to 2 (1 - margin) for
  // any tau, and each is within the margin of the exact static torque's ratio.
  int torqueRows = 0;
  for (const auto& f : families) {
    if (f->kind() != TrajectoryFamilyKind::Torque) continue;
    for (std::size_t k = 0; k + 1 < f->slots().size(); k += 2) {
      const auto& up = f->slots()[k];
      const auto& down = f->slots()[k + 1];
      ASSERT_EQ(up.item, down.item);
      double a = 0.0, b = 0.0;
      f->rowValue(up, sip::Cut{0.05}, a);
      f->rowValue(down, sip::Cut{0.05}, b);
      EXPECT_NEAR(a + b, 2.0 * (1.0 - s.torque_margin), 1e-12);
      ++torqueRows;
    }
  }
  EXPECT_GT(torqueRows, 0);
}

// limits.method hull holds the same limit_margin as the exact rows: the control points within
// [q_min + m, q_max - m], the velocity rows (derivative control points / (v_max T)) within
// +-(1 - m). Checked on the spline itself (dense sampling, independent of the rows): with every
// free control point at its upper (lower) bound the spline reaches q_max - m (q_min + m) at the end
// and never beyond; with a motion scaled so that the largest velocity row is exactly 1 - m, the
// spline's velocity stays within (1 - m) v_max (the hull property) and comes close to it.
TEST(FreeDuration, HullLimitsHoldTheLimitLessTheMargin) {
  const Hrp2 robot;
  TrajectorySettings s = freeSquat();
  s.duration_free = false;
  s.weight_duration = 0.0;
  s.limit_method = TrajectoryLimitMethod::ConvexHull;
  s.limit_margin = 1e-4;  // larger than the default 1e-6, so that its effect is far above rounding
  const auto setup = robot.setup(s);
  TrajectoryEvaluation e(setup);
  const auto families = makeTrajectoryFamilies(e);
  const TrajectoryFamily* drift = nullptr;  // a round needs cut rows: the drift's, one per slot
  for (const auto& f : families)
    if (f->kind() == TrajectoryFamilyKind::Drift) drift = f.get();
  ASSERT_NE(drift, nullptr);
  sip::CutSet cuts({drift->slotCount()});
  for (std::size_t slot = 0; slot < drift->slotCount(); ++slot) cuts.add(0, slot, sip::Cut{0.0}, drift->halfWidth(slot));
  TrajectorySubproblem sub(e, {drift});
  const Eigen::VectorXd x0 = e.initialPoint();
  nlp::Problem& problem = sub.assemble(cuts, x0);
  const Eigen::Index nQ = setup->jointVariables();
  const int nq = setup->nq;
  const Eigen::VectorXd& lo = setup->model.lowerLimits();
  const Eigen::VectorXd& hi = setup->model.upperLimits();
  const Eigen::VectorXd vmax = s.limits.velocity_scale * setup->model.velocityLimits();
  // Dense extremes of the joint spline (normalized time s in [0, 1]) and of its real-time velocity.
  auto extremes = [&](const Eigen::VectorXd& x, Eigen::VectorXd& qmax, Eigen::VectorXd& qmin, Eigen::VectorXd& vratio) {
    e.update(x);
    const BSpline& Q = e.jointSpline();
    qmax = Eigen::VectorXd::Constant(nq, -1e300);
    qmin = Eigen::VectorXd::Constant(nq, 1e300);
    vratio = Eigen::VectorXd::Zero(nq);
    for (int k = 0; k <= 20000; ++k) {
      const double sk = k / 20000.0;
      const Eigen::VectorXd q = Q.evaluate(sk), qs = Q.evaluate(sk, 1);
      qmax = qmax.cwiseMax(q);
      qmin = qmin.cwiseMin(q);
      for (int c = 0; c < nq; ++c)
        if (std::isfinite(vmax[c]) && vmax[c] > 0.0) vratio[c] = std::max(vratio[c], std::abs(qs[c]) / (s.duration * vmax[c]));
    }
  };
  int joints = 0;
  for (int side : {+1, -1}) {
    Eigen::VectorXd x = x0;
    for (Eigen::Index i = 0; i < nQ; ++i) {
      const double b = side > 0 ? problem.variableUpper()[i] : problem.variableLower()[i];
      const int c = static_cast<int>(i % nq);
      if (!std::isfinite(b)) continue;
      EXPECT_NEAR(b, side > 0 ? hi[c] - s.limit_margin : lo[c] + s.limit_margin, 1e-14);
      x[i] = b;
    }
    Eigen::VectorXd qmax, qmin, vr;
    extremes(x, qmax, qmin, vr);
    for (int c = 0; c < nq; ++c) {
      if (!std::isfinite(hi[c]) || !std::isfinite(lo[c])) continue;
      if (side > 0) {
        EXPECT_NEAR(qmax[c], hi[c] - s.limit_margin, 1e-12) << c;  // the clamped end: the last control point
      } else {
        EXPECT_NEAR(qmin[c], lo[c] + s.limit_margin, 1e-12) << c;
      }
      ++joints;
    }
  }
  EXPECT_GT(joints, nq);
  // Velocity rows: bounds and the spline's velocity.
  const nlp::VariableBlock vb = problem.constraintBlock("velocity_limits");
  ASSERT_GT(vb.size, 0);
  for (Eigen::Index r = vb.offset; r < vb.offset + vb.size; ++r) {
    EXPECT_EQ(problem.constraintUpper()[r], 1.0 - s.limit_margin);
    EXPECT_EQ(problem.constraintLower()[r], -(1.0 - s.limit_margin));
  }
  Eigen::VectorXd dir = contacto::testing::perturbedStart(e) - x0;
  dir.tail(dir.size() - nQ).setZero();
  Eigen::VectorXd g(problem.numConstraints());
  problem.setVariables(x0 + dir);
  problem.constraints(g);
  const double largest = g.segment(vb.offset, vb.size).cwiseAbs().maxCoeff();  // rows linear in dir (q0 still: 0)
  ASSERT_GT(largest, 1e-6);
  const Eigen::VectorXd x = x0 + dir * ((1.0 - s.limit_margin) / largest);
  problem.setVariables(x);
  problem.constraints(g);
  EXPECT_NEAR(g.segment(vb.offset, vb.size).cwiseAbs().maxCoeff(), 1.0 - s.limit_margin, 1e-12);
  Eigen::VectorXd qmax, qmin, vr;
  extremes(x, qmax, qmin, vr);
  std::printf("hull velocity rows at 1 - m: spline's max |v| / v_max %.6f\n", vr.maxCoeff());
  EXPECT_LE(vr.maxCoeff(), 1.0 - s.limit_margin + 1e-12);
  EXPECT_GT(vr.maxCoeff(), 0.25);  // conservative (0.53 measured), not vacuous
}

TEST(FreeDuration, BadDurationSettingsAreInputErrors) {
  const Hrp2 robot;
  auto expectError = [&](TrajectorySettings s, const std::string& what) {
    try {
      robot.setup(s);
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("duration"), std::string::npos) << e.what();
    }
  };
  TrajectorySettings s = freeSquat();
  s.duration_min = 2.0;  // initial 1.9 outside
  expectError(s, "initial below min");
  s = freeSquat();
  s.duration_max = s.duration_min;
  expectError(s, "empty interval");
  s = freeSquat();
  s.duration_min = 0.0;
  expectError(s, "min 0");
  s = freeSquat();
  s.duration_free = false;
  expectError(s, "weight on a fixed duration");
  s = freeSquat();
  s.weight_duration = -1.0;
  expectError(s, "negative weight");
}
