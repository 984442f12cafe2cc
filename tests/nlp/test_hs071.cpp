// HS071 (Hock & Schittkowski problem 71, IPOPT's reference example) through solve().
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/nlp/solve.hpp"
#include "test_problems.hpp"

using namespace contacto::nlp;
using namespace contacto::nlp::testing;

namespace {

// Published optimum of HS071 (Hock & Schittkowski 1981; IPOPT documentation).
const Eigen::Vector4d kXStar(1.0, 4.74299963, 3.82114998, 1.37940829);
constexpr double kFStar = 17.0140173;

SolverSettings quiet() {
  SolverSettings s;
  s.print_level = 0;
  return s;
}

void expectHs071Optimum(const SolverResults& r) {
  ASSERT_TRUE(isSolved(r.status)) << toString(r.status) << " " << r.message;
  EXPECT_EQ(r.status, SolverStatus::Solved);
  ASSERT_EQ(r.x.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.x[i], kXStar[i], 1e-6) << "x[" << i << "]";
  EXPECT_NEAR(r.objective, kFStar, 1e-6);
  // g and the reported violation agree with a direct evaluation at the returned x.
  const Eigen::Vector4d& x = r.x;
  ASSERT_EQ(r.g.size(), 2);
  EXPECT_NEAR(r.g[0], x.prod(), 1e-12);
  EXPECT_NEAR(r.g[1], x.squaredNorm(), 1e-12);
  // IPOPT relaxes bounds by bound_relax_factor = 1e-8 (relative): 25 * 1e-8 = 2.5e-7.
  EXPECT_LE(r.max_constraint_violation, 1e-6);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(r.solve_time_s, 0.0);
}

}  // namespace

TEST(Hs071, ExactHessianReachesTheKnownOptimum) {
  Problem p;
  buildHs071(p);
  const SolverResults r = solve(p, quiet());
  expectHs071Optimum(r);
  // KKT stationarity with IPOPT's sign convention: grad f + J^T lambda - z_L + z_U = 0.
  Problem q;
  buildHs071(q);
  q.finalize();
  q.setVariables(r.x);
  Eigen::VectorXd grad(4), jac(q.jacobianNonZeros());
  q.gradient(grad);
  q.jacobianValues(jac);
  Eigen::VectorXd residual = grad - r.z_lower + r.z_upper;
  for (std::size_t k = 0; k < q.jacobianStructure().size(); ++k)
    residual[q.jacobianStructure()[k].col] += jac[static_cast<Eigen::Index>(k)] * r.lambda[q.jacobianStructure()[k].row];
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-6);
  // x0 sits on its lower bound 1: positive bound multiplier.
  EXPECT_GT(r.z_lower[0], 1e-3);
}

TEST(Hs071, LimitedMemoryReachesTheSameOptimum) {
  Problem p;
  buildHs071(p);
  SolverSettings s = quiet();
  s.hessian = HessianMode::LimitedMemory;
  const SolverResults r = solve(p, s);
  expectHs071Optimum(r);
}

TEST(Hs071, VariablesSplitOverTwoSetsInAnyOrder) {
  // x2, x3 in set "b" (registered first, offset 0), x0, x1 in set "a" (offset 2).
  Problem p;
  const VariableBlock b = p.addVariableSet(VariableSet("b", Eigen::Vector2d(1, 1), Eigen::Vector2d(5, 5),
                                                       Eigen::Vector2d(5, 1)));
  const VariableBlock a = p.addVariableSet(VariableSet("a", Eigen::Vector2d(1, 1), Eigen::Vector2d(5, 5),
                                                       Eigen::Vector2d(1, 5)));
  EXPECT_EQ(b.offset, 0);
  EXPECT_EQ(a.offset, 2);
  EXPECT_EQ(p.variables().offset("a"), 2);
  const Index4 idx{a.offset, a.offset + 1, b.offset, b.offset + 1};
  p.addCostTerm(std::make_unique<Hs071Cost>(idx));
  p.addConstraintSet(std::make_unique<Hs071Sphere>(idx));  // rows: sphere first, then product
  p.addConstraintSet(std::make_unique<Hs071Product>(25.0, idx));
  const SolverResults r = solve(p, quiet());
  ASSERT_EQ(r.status, SolverStatus::Solved);
  const Eigen::Vector4d x(r.x[2], r.x[3], r.x[0], r.x[1]);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[i], kXStar[i], 1e-6);
  EXPECT_EQ(p.constraintBlock("hs071_product").offset, 1);
  EXPECT_NEAR(r.g[1], x.prod(), 1e-12);
  EXPECT_NEAR(r.g[0], x.squaredNorm(), 1e-12);
}

TEST(Hs071, IterationLimitIsNotSolved) {
  Problem p;
  buildHs071(p);
  SolverSettings s = quiet();
  s.max_iterations = 2;
  const SolverResults r = solve(p, s);
  EXPECT_EQ(r.status, SolverStatus::IterationLimit);
  EXPECT_FALSE(isSolved(r.status));
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(toString(r.status), "iteration_limit");
}

TEST(Hs071, ExtraOptionsAreParsedByTheirIpoptType) {
  Problem p;
  buildHs071(p);
  SolverSettings s = quiet();
  s.extra_options["max_iter"] = "3";            // integer
  s.extra_options["bound_push"] = "0.001";      // number
  s.extra_options["nlp_scaling_method"] = "none";  // string
  const SolverResults r = solve(p, s);
  EXPECT_EQ(r.status, SolverStatus::IterationLimit);
  EXPECT_EQ(r.iterations, 3);
}

TEST(Hs071, BadSettingsThrowInputErrorNamingTheField) {
  Problem p;
  buildHs071(p);
  auto expectError = [&](const SolverSettings& s, const std::string& fragment) {
    try {
      solve(p, s);
      ADD_FAILURE() << "expected InputError mentioning " << fragment;
    } catch (const contacto::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  SolverSettings s = quiet();
  s.tolerance = 0.0;
  expectError(s, "SolverSettings.tolerance");
  s = quiet();
  s.max_iterations = -1;
  expectError(s, "SolverSettings.max_iterations");
  s = quiet();
  s.derivative_test = "third-order";
  expectError(s, "SolverSettings.derivative_test");
  s = quiet();
  s.extra_options["no_such_option"] = "1";
  expectError(s, "no_such_option");
  s = quiet();
  s.extra_options["max_iter"] = "many";
  expectError(s, "expected an integer");
  s = quiet();
  s.extra_options["mu_strategy"] = "sideways";
  expectError(s, "mu_strategy");
  s = quiet();
  s.linear_solver = "no-such-solver";
  expectError(s, "linear_solver");
  s = quiet();
  s.warm_start = true;  // without previous results
  expectError(s, "SolverSettings.warm_start");
  s = quiet();
  s.warm_start_bound_push = 0.5;
  expectError(s, "SolverSettings.warm_start_bound_push");
}

TEST(Hs071, WarmStartFromANeighbouringSolutionNeedsFewerIterations) {
  Problem first;
  buildHs071(first);
  const SolverResults previous = solve(first, quiet());
  ASSERT_EQ(previous.status, SolverStatus::Solved);

  // A perturbed problem: product bound 25 -> 25.5.
  Problem cold_problem;
  buildHs071(cold_problem, 25.5);
  const SolverResults cold = solve(cold_problem, quiet());
  ASSERT_EQ(cold.status, SolverStatus::Solved);

  Problem warm_problem;
  buildHs071(warm_problem, 25.5);
  SolverSettings s = quiet();
  s.warm_start = true;
  const SolverResults warm = solve(warm_problem, s, &previous);
  ASSERT_EQ(warm.status, SolverStatus::Solved);
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_LT((warm.x - cold.x).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(warm.g[0], 25.5, 1e-6);  // the perturbed constraint is active at the new optimum
  // A larger warm-start bound push (the trajectory problem's 1e-5) reaches the same optimum.
  s.warm_start_bound_push = 1e-5;
  Problem pushed_problem;
  buildHs071(pushed_problem, 25.5);
  const SolverResults pushed = solve(pushed_problem, s, &previous);
  ASSERT_EQ(pushed.status, SolverStatus::Solved);
  EXPECT_LT((pushed.x - cold.x).cwiseAbs().maxCoeff(), 1e-6);
  s.warm_start_bound_push.reset();
  // The warm-start results must fit the problem.
  SolverResults wrong = previous;
  wrong.x.resize(3);
  EXPECT_THROW(solve(warm_problem, s, &wrong), contacto::LogicError);
}

TEST(Hs071, ProgressCallbackOncePerIterationAndCancel) {
  Problem p;
  buildHs071(p);
  std::vector<IterationInfo> seen;
  const SolverResults r = solve(p, quiet(), nullptr, [&](const IterationInfo& info) {
    seen.push_back(info);
    return true;
  });
  ASSERT_EQ(r.status, SolverStatus::Solved);
  ASSERT_EQ(static_cast<int>(seen.size()), r.iterations + 1);  // iterations 0..N
  for (std::size_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k].iteration, static_cast<int>(k));
  EXPECT_NEAR(seen.back().objective, r.objective, 1e-6);  // internal iterate vs. x projected into the bounds
  EXPECT_LT(seen.back().inf_pr, 1e-7);
  EXPECT_GT(seen.front().mu, seen.back().mu);  // the barrier parameter decreased

  Problem q;
  buildHs071(q);
  int calls = 0;
  const SolverResults stopped = solve(q, quiet(), nullptr, [&](const IterationInfo& info) {
    ++calls;
    return info.iteration < 3;
  });
  EXPECT_EQ(stopped.status, SolverStatus::UserStop);
  EXPECT_FALSE(isSolved(stopped.status));
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(stopped.iterations, 3);
}

TEST(Hs071, LimitedMemoryOnlyComponentRejectsExactHessian) {
  // The sphere constraint, but claiming to have no Hessian.
  class NoHessianSphere : public Hs071Sphere {
   public:
    bool hasHessian() const override { return false; }
  };
  Problem p;
  p.addVariableSet(VariableSet("x", Eigen::VectorXd::Constant(4, 1.0), Eigen::VectorXd::Constant(4, 5.0),
                               Eigen::Vector4d(1.0, 5.0, 5.0, 1.0)));
  p.addCostTerm(std::make_unique<Hs071Cost>());
  p.addConstraintSet(std::make_unique<Hs071Product>());
  p.addConstraintSet(std::make_unique<NoHessianSphere>());
  EXPECT_THROW(solve(p, quiet()), contacto::InputError);
  SolverSettings s = quiet();
  s.hessian = HessianMode::LimitedMemory;
  expectHs071Optimum(solve(p, s));
}

TEST(Hs071, ComponentExceptionsAreRethrown) {
  class ThrowingCost : public Hs071Cost {
   public:
    double value() const override { throw contacto::NumericError("cost blew up"); }
  };
  Problem p;
  p.addVariableSet(VariableSet("x", Eigen::VectorXd::Constant(4, 1.0), Eigen::VectorXd::Constant(4, 5.0),
                               Eigen::Vector4d(1.0, 5.0, 5.0, 1.0)));
  p.addCostTerm(std::make_unique<ThrowingCost>());
  EXPECT_THROW(solve(p, quiet()), contacto::NumericError);
}

TEST(SolverStatusNames, AreDistinctAndOnlySolvedCountsAsSolved) {
  const SolverStatus all[] = {SolverStatus::Solved,        SolverStatus::SolvedToAcceptableLevel,
                              SolverStatus::Infeasible,    SolverStatus::IterationLimit,
                              SolverStatus::TimeLimit,     SolverStatus::Diverging,
                              SolverStatus::RestorationFailed, SolverStatus::InvalidNumber,
                              SolverStatus::UserStop,      SolverStatus::Error};
  std::set<std::string_view> names;
  int solved = 0;
  for (SolverStatus s : all) {
    names.insert(toString(s));
    solved += isSolved(s) ? 1 : 0;
  }
  EXPECT_EQ(names.size(), std::size(all));
  EXPECT_EQ(solved, 2);
}
