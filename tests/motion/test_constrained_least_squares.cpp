// The solver on a planar 3-link arm, where reachability and the optimal residual of an
// unreachable target are known in closed form.
#include <cmath>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/motion/constrained_least_squares.hpp"
#include "testing/finite_difference.hpp"

using namespace contacto;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

const double kLengths[3] = {0.5, 0.4, 0.3};

Eigen::Vector2d tip(const VectorXd& q) {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double a = 0.0;
  for (int i = 0; i < 3; ++i) {
    a += q[i];
    p += kLengths[i] * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  return p;
}

MatrixXd tipJacobian(const VectorXd& q) {
  MatrixXd J = MatrixXd::Zero(2, 3);
  double a = 0.0;
  for (int i = 0; i < 3; ++i) {
    a += q[i];
    for (int j = 0; j <= i; ++j) {
      J(0, j) -= kLengths[i] * std::sin(a);
      J(1, j) += kLengths[i] * std::cos(a);
    }
  }
  return J;
}

/// Hard: tip at `target`; soft: posture toward q_ref with weight w.
LeastSquaresProblem armProblem(const Eigen::Vector2d& target, const VectorXd& q_ref, double w,
                               const VectorXd& lo = VectorXd::Constant(3, -10),
                               const VectorXd& hi = VectorXd::Constant(3, 10)) {
  LeastSquaresProblem p;
  p.variables = 3;
  p.hard_rows = 2;
  p.soft_rows = 3;
  p.lower = lo;
  p.upper = hi;
  p.evaluate = [=](const VectorXd& q, VectorXd& rh, MatrixXd& Jh, VectorXd& rs, MatrixXd& Js) {
    rh = tip(q) - target;
    Jh = tipJacobian(q);
    rs = std::sqrt(w) * (q - q_ref);
    Js = std::sqrt(w) * MatrixXd::Identity(3, 3);
  };
  return p;
}

}  // namespace

TEST(ConstrainedLeastSquares, AnalyticJacobianOfTheTestArmMatchesFiniteDifferences) {
  const VectorXd q = (VectorXd(3) << 0.3, -0.7, 1.1).finished();
  const MatrixXd fd = contacto::testing::centralJacobian([](const VectorXd& x) { return VectorXd(tip(x)); }, q);
  EXPECT_LT((fd - tipJacobian(q)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ConstrainedLeastSquares, ReachesTargetExactlyAndIsPostureOptimalOnTheConstraint) {
  const VectorXd q_ref = (VectorXd(3) << 0.2, 0.5, 0.4).finished();
  const Eigen::Vector2d target(0.6, 0.5);
  const auto res = solveConstrainedLeastSquares(armProblem(target, q_ref, 1e-2), q_ref);
  ASSERT_EQ(res.status, IkStatus::Converged) << toString(res.status);
  EXPECT_LT((tip(res.x) - target).cwiseAbs().maxCoeff(), 1e-10);
  // First-order optimality of min |q - q_ref|^2 s.t. tip(q) = target: the cost gradient lies in
  // the row space of the constraint Jacobian (checked with an SVD null-space basis of an FD Jacobian).
  const MatrixXd J = contacto::testing::centralJacobian([](const VectorXd& x) { return VectorXd(tip(x)); }, res.x);
  Eigen::JacobiSVD<MatrixXd> svd(J, Eigen::ComputeFullV);
  const VectorXd null_dir = svd.matrixV().col(2);
  EXPECT_LT(std::abs(null_dir.dot(res.x - q_ref)), 1e-7);
  // And it is a minimum along the constraint curve: moving along the null direction and
  // re-projecting onto the constraint never lowers the cost.
  const double cost = (res.x - q_ref).squaredNorm();
  for (double eps : {-1e-2, 1e-2}) {
    auto proj = solveConstrainedLeastSquares(armProblem(target, res.x + eps * null_dir, 0.0), res.x + eps * null_dir);
    // weight 0: pure min-norm projection from the perturbed point
    if (proj.converged()) {
      EXPECT_GE((proj.x - q_ref).squaredNorm(), cost - 1e-12);
    }
  }
}

TEST(ConstrainedLeastSquares, UnreachableTargetIsReportedWithTheClosedFormResidual) {
  const VectorXd q0 = (VectorXd(3) << 0.2, 0.5, 0.4).finished();
  const Eigen::Vector2d target(1.5, 1.0);  // |target| = 1.80 > reach 1.2
  const auto res = solveConstrainedLeastSquares(armProblem(target, q0, 1e-2), q0);
  EXPECT_EQ(res.status, IkStatus::Infeasible) << toString(res.status);
  // The closest reachable point is the straight arm pointing at the target.
  EXPECT_NEAR((tip(res.x) - target).norm(), target.norm() - 1.2, 1e-6);
}

TEST(ConstrainedLeastSquares, BoundsHoldAndTheTaskIsStillMetWhenReachable) {
  // Joints 2 and 3 limited to +-0.02 around a configuration q* that reaches the target; the
  // posture-optimal unbounded solution lies outside that box, so the bounds bind.
  const VectorXd q_ref = (VectorXd(3) << 0.0, 0.5, 0.5).finished();
  const VectorXd q_star = (VectorXd(3) << 0.5, 0.1, -0.05).finished();
  const VectorXd lo = (VectorXd(3) << -3, q_star[1] - 0.02, q_star[2] - 0.02).finished();
  const VectorXd hi = (VectorXd(3) << 3, q_star[1] + 0.02, q_star[2] + 0.02).finished();
  const Eigen::Vector2d target = tip(q_star);
  const auto free = solveConstrainedLeastSquares(armProblem(target, q_ref, 1e-2), q_ref);
  ASSERT_TRUE(free.converged());
  ASSERT_FALSE((free.x.array() >= lo.array()).all() && (free.x.array() <= hi.array()).all());
  const auto res = solveConstrainedLeastSquares(armProblem(target, q_ref, 1e-2, lo, hi), q_ref);
  ASSERT_EQ(res.status, IkStatus::Converged) << toString(res.status);
  EXPECT_TRUE((res.x.array() >= lo.array()).all() && (res.x.array() <= hi.array()).all());
  EXPECT_LT((tip(res.x) - target).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(ConstrainedLeastSquares, RejectsInconsistentSizes) {
  auto p = armProblem({0.5, 0.5}, VectorXd::Zero(3), 1.0);
  EXPECT_THROW(solveConstrainedLeastSquares(p, VectorXd::Zero(2)), NumericError);
  p.lower[1] = 11;
  EXPECT_THROW(solveConstrainedLeastSquares(p, VectorXd::Zero(3)), NumericError);
}
