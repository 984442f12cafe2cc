// The exact pieces of the trajectory problem: joint position / velocity limit polynomials, rest
// rows, duration scaling, goals and the quadratic spline costs, each against an independent
// evaluation (de Boor evaluation of the spline, a real-time spline, dense sampling, quadrature,
// central differences).
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/motion/whole_body_ik.hpp"
#include "contacto/poly/interval_minimum.hpp"
#include "contacto/trajectory/boundary_conditions.hpp"
#include "contacto/trajectory/duration.hpp"
#include "contacto/trajectory/goals.hpp"
#include "contacto/trajectory/joint_limits.hpp"
#include "contacto/trajectory/spline_costs.hpp"
#include "testing/data.hpp"

using namespace contacto;
using contacto::testing::robotFile;

namespace {

BSpline testSpline(int dim, int n, double phase, const std::vector<double>* knots = nullptr) {
  Eigen::MatrixXd P(dim, n);
  for (int i = 0; i < dim; ++i)
    for (int k = 0; k < n; ++k) P(i, k) = 0.4 * std::sin(0.9 * i + 1.3 * k + phase) + 0.05 * k;
  return BSpline(5, knots ? *knots : BSpline::clampedUniformKnots(5, n, 0.0, 1.0), P);
}

TEST(JointLimitPolynomials, AreTheSplineOnTheIntervalExactly) {
  const BSpline q = testSpline(3, 10, 0.2);
  const double sa = 0.21, sb = 0.33;  // span [1/5, 2/5]
  const SpanBasis basis = spanBasis(q, sa, sb, 8);
  for (int c = 0; c < 3; ++c) {
    LimitPolynomial lo, hi, vmax, vmin;
    positionLimitPolynomials(basis, q, c, -0.3, 0.45, lo, hi);
    const double T = 1.7, v = 2.5;
    velocityLimitPolynomials(basis, q, c, v, T, vmax, vmin);
    for (double s : {sa, 0.25, 0.3, sb}) {
      const double sigma = s - basis.s_mid;
      auto eval = [&](const Eigen::VectorXd& g) {
        double r = 0.0;
        for (Eigen::Index j = g.size(); j-- > 0;) r = r * sigma + g[j];
        return r;
      };
      const double qs = q.evaluate(s)[c], qd = q.evaluate(s, 1)[c];  // qd = Q_s
      EXPECT_NEAR(eval(lo.coefficients), qs + 0.3, 1e-12);
      EXPECT_NEAR(eval(hi.coefficients), 0.45 - qs, 1e-12);
      EXPECT_NEAR(eval(vmax.coefficients), v * T - qd, 1e-11);  // |q'| = |Q_s| / T <= v
      EXPECT_NEAR(eval(vmin.coefficients), v * T + qd, 1e-11);
    }
    // Affine: the Jacobians reproduce a change of the control points and of T exactly.
    Eigen::MatrixXd P = q.controlPoints();
    Eigen::VectorXd dPc = Eigen::VectorXd::Zero(q.degree() + 1);
    for (int k = 0; k <= q.degree(); ++k) dPc[k] = 0.01 * (k + 1) * (c % 2 ? -1 : 1);
    P.row(c).segment(basis.first, q.degree() + 1) += dPc.transpose();
    BSpline q2 = q;
    q2.setControlPoints(P);
    LimitPolynomial lo2, hi2, vmax2, vmin2;
    positionLimitPolynomials(basis, q2, c, -0.3, 0.45, lo2, hi2);
    velocityLimitPolynomials(basis, q2, c, 2.5, 1.9, vmax2, vmin2);
    EXPECT_LT((lo2.coefficients - lo.coefficients - lo.jacobian * dPc).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((hi2.coefficients - hi.coefficients - hi.jacobian * dPc).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((vmax2.coefficients - vmax.coefficients - vmax.jacobian * dPc - 0.2 * vmax.duration_jacobian)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    EXPECT_LT((vmin2.coefficients - vmin.coefficients - vmin.jacobian * dPc - 0.2 * vmin.duration_jacobian)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
  }
}

TEST(JointLimitPolynomials, IntervalMinimumIsExact) {
  // The polynomial's analytic minimum over the interval equals the spline's minimum found by
  // dense sampling (no Taylor error: the piece is the spline itself).
  const BSpline q = testSpline(2, 9, 1.0);
  for (const auto& [sa, sb] : {std::pair{0.0, 0.25}, std::pair{0.5, 0.75}, std::pair{0.76, 1.0}}) {
    const SpanBasis basis = spanBasis(q, sa, sb, 8);
    for (int c = 0; c < 2; ++c) {
      LimitPolynomial lo, hi;
      positionLimitPolynomials(basis, q, c, -1.0, 1.0, lo, hi);
      const poly::IntervalMinimum m = poly::intervalMinimum(
          std::span<const double>(lo.coefficients.data(), static_cast<std::size_t>(lo.coefficients.size())),
          sa - basis.s_mid, sb - basis.s_mid);
      double sampled = 1e300;
      for (int i = 0; i <= 20000; ++i) sampled = std::min(sampled, q.evaluate(sa + (sb - sa) * i / 20000.0)[c] + 1.0);
      EXPECT_LE(m.value, sampled + 1e-12);
      EXPECT_NEAR(m.value, sampled, 1e-9);
    }
  }
}

TEST(JointLimitPolynomials, Errors) {
  const BSpline q = testSpline(2, 9, 1.0);
  const SpanBasis basis = spanBasis(q, 0.0, 0.25, 8);
  LimitPolynomial a, b;
  EXPECT_THROW(positionLimitPolynomials(basis, q, 2, -1, 1, a, b), NumericError);
  EXPECT_THROW(velocityLimitPolynomials(basis, q, 0, 0.0, 1.0, a, b), NumericError);
  EXPECT_THROW(velocityLimitPolynomials(basis, q, 0, 1.0, -1.0, a, b), NumericError);
  EXPECT_THROW(spanBasis(q, 0.2, 0.3, 8), NumericError);  // straddles the knot 0.25
}

TEST(RestRows, AreTheEndDerivatives) {
  const BSpline q = testSpline(3, 10, 0.4);
  const std::vector<RestRow> rows = restRows(q);
  ASSERT_EQ(rows.size(), 4u);
  for (const RestRow& r : rows) {
    const Eigen::VectorXd d = q.controlPoints().middleCols(r.first, q.degree() + 1) * r.coefficients;
    EXPECT_LT((d - q.evaluate(r.s, r.order)).cwiseAbs().maxCoeff(), 1e-9 * (1 + d.norm()));
  }
  // Three equal control points at each end: the rows vanish, the spline starts and ends at rest.
  Eigen::MatrixXd P = q.controlPoints();
  P.col(1) = P.col(2) = P.col(0);
  P.col(8) = P.col(7) = P.col(9);
  BSpline still = q;
  still.setControlPoints(P);
  for (const RestRow& r : rows) {
    const Eigen::VectorXd d = still.controlPoints().middleCols(r.first, q.degree() + 1) * r.coefficients;
    EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT(still.evaluate(r.s, r.order).cwiseAbs().maxCoeff(), 1e-10);
  }
  EXPECT_THROW(restRows(q, 0), InputError);
}

TEST(Duration, JetScalingRoundTripsAndMatchesTheChainRule) {
  // x(t) = X(t / T) with X(s) = sin(3 s): real-time coefficient j is X^(j)(s_mid) / (j! T^j).
  Jet<5> X;
  const double smid = 0.4, T = 1.6;
  for (int j = 0; j <= 5; ++j) {
    const double d = std::pow(3.0, j) * std::sin(3 * smid + j * M_PI / 2);
    X[j] = d / std::tgamma(j + 1);
  }
  const Jet<5> x = toRealTime(X, T);
  for (int j = 0; j <= 5; ++j) EXPECT_NEAR(x[j], X[j] / std::pow(T, j), 1e-14);
  const Jet<5> back = toNormalizedTime(x, T);
  for (int j = 0; j <= 5; ++j) EXPECT_NEAR(back[j], X[j], 1e-13);
}

// ---- goals --------------------------------------------------------------------------------------

struct Humanoid {
  Model model;
  FixedRoot root;
  BSpline q;
};

Humanoid hrp2() {
  Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  FixedRoot root(m, "RLEG_LINK5", Eigen::Isometry3d::Identity());
  Eigen::MatrixXd P(m.nq(), 9);
  for (int i = 0; i < m.nq(); ++i)
    for (int k = 0; k < 9; ++k) P(i, k) = q0[i] + 0.15 * std::sin(0.7 * i + 1.1 * k);
  BSpline q(5, BSpline::clampedUniformKnots(5, 9, 0.0, 1.0), P);
  return {std::move(m), std::move(root), std::move(q)};
}

/// Central differences of a goal's value w.r.t. the control points it lists.
Eigen::MatrixXd goalFiniteDifferences(const std::function<GoalValue(const BSpline&)>& goal, const BSpline& q,
                                      const GoalValue& g0, double h = 1e-6) {
  const int nq = q.dimension();
  Eigen::MatrixXd J(g0.value.size(), g0.jacobian.cols());
  for (std::size_t b = 0; b < g0.control_points.size(); ++b)
    for (int c = 0; c < nq; ++c) {
      Eigen::MatrixXd P = q.controlPoints();
      BSpline qp = q, qm = q;
      P(c, g0.control_points[b]) += h;
      qp.setControlPoints(P);
      P(c, g0.control_points[b]) -= 2 * h;
      qm.setControlPoints(P);
      J.col(static_cast<Eigen::Index>(b) * nq + c) = (goal(qp).value - goal(qm).value) / (2 * h);
    }
  return J;
}

TEST(Goals, CenterOfMassOffsetValueAndJacobian) {
  const Humanoid h = hrp2();
  const Eigen::Vector3d offset(0.01, -0.02, -0.1);
  auto goal = [&](const BSpline& q) { return centerOfMassOffsetGoal(h.model, h.root, q, offset); };
  const GoalValue g = goal(h.q);
  // Clamped spline: Q(0) = P_0, Q(1) = P_{n-1}.
  ASSERT_EQ(g.control_points, (std::vector<int>{0, 8}));
  Data<double> d(h.model);
  forwardKinematics(h.model, h.root, d, h.q.controlPoints().col(8));
  const Eigen::Vector3d c1 = centerOfMass(h.model, d);
  forwardKinematics(h.model, h.root, d, h.q.controlPoints().col(0));
  const Eigen::Vector3d c0 = centerOfMass(h.model, d);
  EXPECT_LT((g.value - (c1 - c0 - offset)).norm(), 1e-12);
  const Eigen::MatrixXd fd = goalFiniteDifferences(goal, h.q, g);
  EXPECT_LT((g.jacobian - fd).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_GT(fd.cwiseAbs().maxCoeff(), 0.05);
}

TEST(Goals, FramePoseValueAndExactJacobian) {
  const Humanoid h = hrp2();
  const std::size_t hand = h.model.linkIndex("LARM_LINK6");
  const Eigen::Vector3d point(0.0, 0.0, -0.1);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
  target.translation() << 0.3, 0.4, 0.9;
  const double s = 0.57;
  auto goal = [&](const BSpline& q) { return framePoseGoal(h.model, h.root, q, hand, point, s, target); };
  const GoalValue g = goal(h.q);
  EXPECT_GT(g.value.tail<3>().norm(), 0.5);  // a large orientation error: the log's Jacobian matters
  const Eigen::MatrixXd fd = goalFiniteDifferences(goal, h.q, g);
  EXPECT_LT((g.jacobian - fd).cwiseAbs().maxCoeff(), 1e-7) << (g.jacobian - fd).cwiseAbs().maxCoeff();
  // At the target the error vanishes.
  Data<double> d(h.model);
  forwardKinematics(h.model, h.root, d, h.q.evaluate(s));
  const Pose<double> pose = framePose(h.model, d, hand);
  Eigen::Isometry3d at = toIsometry(pose);
  at.translation() = pose.translation + pose.rotation * point;
  EXPECT_LT(framePoseGoal(h.model, h.root, h.q, hand, point, s, at).value.norm(), 1e-12);
}

TEST(Goals, InverseLeftJacobianOfTheLogarithm) {
  for (const Eigen::Vector3d& phi : {Eigen::Vector3d(0.3, -0.2, 0.9), Eigen::Vector3d(1e-6, 2e-6, -1e-6),
                                     Eigen::Vector3d(2.0, 1.5, -1.0)}) {
    const Eigen::Matrix3d E = Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix();
    const Eigen::Matrix3d Jinv = inverseLeftJacobianSO3(phi);
    const double h = 1e-7;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d w = Eigen::Vector3d::Unit(a);
      const Eigen::Vector3d lp = rotationLog(Eigen::AngleAxisd(h, w).toRotationMatrix() * E);
      const Eigen::Vector3d lm = rotationLog(Eigen::AngleAxisd(-h, w).toRotationMatrix() * E);
      EXPECT_LT(((lp - lm) / (2 * h) - Jinv.col(a)).norm(), 1e-7) << phi.transpose();
    }
  }
  EXPECT_THROW(inverseLeftJacobianSO3(Eigen::Vector3d(M_PI, 0, 0)), NumericError);
}

// ---- quadratic spline costs -------------------------------------------------------------------

double simpson(const std::function<double(double)>& f, const std::vector<double>& cuts, int n = 4000) {
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1], h = (b - a) / n, e = 1e-12 * (b - a);
    double s = f(a + e) + f(b - e);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
    total += s * h / 3.0;
  }
  return total;
}

TEST(SplineCosts, ValuesAreRealTimeIntegrals) {
  const BSpline q = testSpline(3, 10, 0.1);
  const std::vector<double> rk{0, 0, 0, 0, 0.3, 0.55, 1, 1, 1, 1};
  Eigen::MatrixXd R(3, 6);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 6; ++k) R(i, k) = 0.2 * std::cos(i + 0.8 * k);
  const BSpline ref(3, rk, R);
  const Eigen::VectorXd w = Eigen::Vector3d(1.0, 0.5, 2.0);
  const double T = 1.8;
  std::vector<double> knots = q.knots();
  for (double& u : knots) u *= T;
  const BSpline real(q.degree(), knots, q.controlPoints());
  std::vector<double> cuts = real.breakpoints();
  for (double b : ref.breakpoints()) cuts.push_back(b * T);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }),
             cuts.end());
  const SplineQuadraticCost jerk = SplineQuadraticCost::jerk(q, w);
  const double jerk_quad = simpson(
      [&](double t) {
        const Eigen::Vector3d d = real.evaluate(t, 3);
        return d.dot(w.asDiagonal() * d);
      },
      cuts);
  EXPECT_NEAR(jerk.value(q.controlPoints(), T), jerk_quad, 1e-8 * jerk_quad);
  const SplineQuadraticCost track = SplineQuadraticCost::reference(q, ref, w);
  const double track_quad = simpson(
      [&](double t) {
        const Eigen::Vector3d d = real.evaluate(t) - ref.evaluate(t / T);
        return d.dot(w.asDiagonal() * d);
      },
      cuts);
  EXPECT_NEAR(track.value(q.controlPoints(), T), track_quad, 1e-9 * (1 + track_quad));
  EXPECT_GT(track_quad, 0.01);
  // Zero at the reference itself.
  EXPECT_NEAR(SplineQuadraticCost::reference(q, q, w).value(q.controlPoints(), T), 0.0, 1e-12);
}

TEST(SplineCosts, GradientsAndHessiansMatchFiniteDifferences) {
  const BSpline q = testSpline(2, 8, 0.3);
  const BSpline ref = testSpline(2, 6, 1.2);
  const Eigen::VectorXd w = Eigen::Vector2d(1.3, 0.7);
  for (const SplineQuadraticCost& cost : {SplineQuadraticCost::jerk(q, w), SplineQuadraticCost::reference(q, ref, w)}) {
    const Eigen::MatrixXd P = q.controlPoints();
    const double T = 1.4;
    const int n = 8, d = 2;
    auto flat = [&](const Eigen::MatrixXd& X, double t) {
      Eigen::VectorXd x(n * d + 1);
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < d; ++c) x[i * d + c] = X(c, i);
      x[n * d] = t;
      return x;
    };
    auto unflat = [&](const Eigen::VectorXd& x, Eigen::MatrixXd& X, double& t) {
      X.resize(d, n);
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < d; ++c) X(c, i) = x[i * d + c];
      t = x[n * d];
    };
    auto grad = [&](const Eigen::VectorXd& x) {
      Eigen::MatrixXd X, dP;
      double t, dT;
      unflat(x, X, t);
      cost.gradient(X, t, dP, dT);
      return flat(dP, dT);
    };
    const Eigen::VectorXd x0 = flat(P, T);
    const Eigen::VectorXd g = grad(x0);
    const Eigen::MatrixXd H = cost.hessian(P, T);
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < x0.size(); ++i) {
      Eigen::VectorXd xp = x0, xm = x0;
      xp[i] += h, xm[i] -= h;
      Eigen::MatrixXd Xp, Xm;
      double tp, tm;
      unflat(xp, Xp, tp), unflat(xm, Xm, tm);
      const double fd = (cost.value(Xp, tp) - cost.value(Xm, tm)) / (2 * h);
      EXPECT_NEAR(g[i], fd, 1e-6 * (1 + std::abs(fd))) << i;
      const Eigen::VectorXd hfd = (grad(xp) - grad(xm)) / (2 * h);
      EXPECT_LT((H.col(i) - hfd).cwiseAbs().maxCoeff(), 1e-5 * (1 + hfd.cwiseAbs().maxCoeff())) << i;
    }
    EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * (1 + H.cwiseAbs().maxCoeff()));
  }
}

}  // namespace
