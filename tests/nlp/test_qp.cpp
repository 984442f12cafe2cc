// Convex problems with independently known solutions, and an infeasible one.
#include <gtest/gtest.h>

#include "contacto/nlp/derivative_check.hpp"
#include "contacto/nlp/solve.hpp"
#include "test_problems.hpp"

using namespace contacto::nlp;
using namespace contacto::nlp::testing;

namespace {

// Projection of p onto {x : a^T x = b, l <= x <= u}: by the KKT conditions x(t) = clamp(p - t a, l, u)
// with a^T x(t) = b; a^T x(t) is monotone non-increasing in t, so t is found by bisection.
Eigen::VectorXd projectOntoBoxedHyperplane(const Eigen::VectorXd& p, const Eigen::VectorXd& a, double b,
                                           const Eigen::VectorXd& l, const Eigen::VectorXd& u, double* t_out) {
  auto x = [&](double t) { return Eigen::VectorXd((p - t * a).cwiseMax(l).cwiseMin(u)); };
  double lo = -1e3, hi = 1e3;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (a.dot(x(mid)) > b ? lo : hi) = mid;
  }
  *t_out = 0.5 * (lo + hi);
  return x(*t_out);
}

}  // namespace

TEST(ConvexQp, ProjectionOntoAHyperplaneWithBounds) {
  const int n = 6;
  Eigen::VectorXd target(n), a(n), l(n), u(n);
  target << 3.0, -2.0, 0.5, 1.5, -0.5, 2.5;
  a << 1.0, 2.0, -1.0, 0.5, 1.0, 1.0;
  l = Eigen::VectorXd::Constant(n, -1.0);
  u = Eigen::VectorXd::Constant(n, 2.0);
  const double b = 1.0;
  double t = 0;
  const Eigen::VectorXd expected = projectOntoBoxedHyperplane(target, a, b, l, u, &t);
  // The data must exercise both bound types and free coordinates.
  int at_lower = 0, at_upper = 0;
  for (int i = 0; i < n; ++i) {
    at_lower += expected[i] <= l[i] + 1e-12;
    at_upper += expected[i] >= u[i] - 1e-12;
  }
  ASSERT_GE(at_lower, 1);
  ASSERT_GE(at_upper, 1);
  ASSERT_LE(at_lower + at_upper, n - 2);

  Problem p;
  const VariableBlock block = p.addVariableSet(VariableSet("x", l, u, Eigen::VectorXd::Zero(n)));
  p.addCostTerm(std::make_unique<DistanceCost>(block, target));
  p.addConstraintSet(std::make_unique<LinearConstraint>("plane", a.transpose(), Eigen::VectorXd::Constant(1, b),
                                                        Eigen::VectorXd::Constant(1, b)));
  EXPECT_LT(checkDerivatives(p, Eigen::VectorXd::LinSpaced(n, -1, 1), Eigen::VectorXd::Constant(1, 0.3)).maxRel(),
            1e-7);

  SolverSettings s;
  s.tolerance = 1e-10;
  const SolverResults r = solve(p, s);
  ASSERT_EQ(r.status, SolverStatus::Solved) << r.message;
  EXPECT_LT((r.x - expected).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_NEAR(r.objective, 0.5 * (expected - target).squaredNorm(), 1e-7);
  EXPECT_NEAR(r.lambda[0], t, 1e-6);  // IPOPT: grad f + lambda a - z_L + z_U = 0, so lambda = t
  EXPECT_NEAR(a.dot(r.x), b, 1e-7);  // bound_relax_factor 1e-8
  EXPECT_NEAR(r.g[0], a.dot(r.x), 1e-14);
}

TEST(ConvexQp, InfeasibleBoundsAgainstAConstraintAreReportedInfeasible) {
  // x >= 1 (bound) and x <= 0 (constraint).
  Problem p;
  const VariableBlock block = p.addVariableSet(VariableSet("x", Eigen::VectorXd::Constant(1, 1.0),
                                                           Eigen::VectorXd::Constant(1, kInf),
                                                           Eigen::VectorXd::Constant(1, 2.0)));
  p.addCostTerm(std::make_unique<DistanceCost>(block, Eigen::VectorXd::Constant(1, 3.0)));
  p.addConstraintSet(std::make_unique<LinearConstraint>("x_le_0", Eigen::MatrixXd::Ones(1, 1),
                                                        Eigen::VectorXd::Constant(1, -kInf),
                                                        Eigen::VectorXd::Constant(1, 0.0)));
  const SolverResults r = solve(p, SolverSettings{});
  EXPECT_EQ(r.status, SolverStatus::Infeasible) << r.message;
  EXPECT_FALSE(isSolved(r.status));
  EXPECT_GT(r.max_constraint_violation, 0.5);  // at best x = 1, violating x <= 0 by 1
}

TEST(ConvexQp, BenchmarkSizedSparseQpHasRightDerivativesAndMeetsKkt) {
  Problem p;
  buildSparseQp(p, 400, 200);
  p.finalize();
  EXPECT_EQ(p.hessianNonZeros(), 400 + 399);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(400, -2, 3);
  EXPECT_LT(checkDerivatives(p, x, Eigen::VectorXd::LinSpaced(200, 0, 1)).maxRel(), 1e-6);

  const SolverResults r = solve(p, SolverSettings{});
  ASSERT_EQ(r.status, SolverStatus::Solved) << r.message;
  EXPECT_LT(r.iterations, 100);
  // KKT at the returned point, assembled independently of IPOPT: stationarity, feasibility,
  // dual feasibility (lambda >= 0 for A x <= b in IPOPT's convention) and complementarity.
  p.setVariables(r.x);
  Eigen::VectorXd grad(400), jac(p.jacobianNonZeros()), g(200);
  p.gradient(grad);
  p.jacobianValues(jac);
  p.constraints(g);
  Eigen::VectorXd residual = grad - r.z_lower + r.z_upper;
  for (std::size_t k = 0; k < p.jacobianStructure().size(); ++k)
    residual[p.jacobianStructure()[k].col] += jac[static_cast<Eigen::Index>(k)] * r.lambda[p.jacobianStructure()[k].row];
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(r.max_constraint_violation, 1e-6);
  int active = 0;
  for (Eigen::Index i = 0; i < 200; ++i) {
    EXPECT_GT(r.lambda[i], -1e-8);
    EXPECT_LT(std::abs(r.lambda[i] * (g[i] - p.constraintUpper()[i])), 1e-6);
    active += r.lambda[i] > 1e-6;
  }
  EXPECT_GT(active, 10);  // the data make many inequalities active
}
