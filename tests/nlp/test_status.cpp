// Outcomes other than "solved": each IPOPT outcome reaches its SolverStatus, never reported solved.
#include <ctime>

#include <gtest/gtest.h>

#include "contacto/nlp/solve.hpp"
#include "test_problems.hpp"

using namespace contacto::nlp;
using namespace contacto::nlp::testing;

namespace {

/// f = -sum x (unbounded below with free variables) or, with `nan_at_start`, NaN everywhere.
class LinearCost : public CostTerm {
 public:
  explicit LinearCost(bool nan_everywhere = false) : CostTerm("linear"), nan_(nan_everywhere) {}
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { sum_ = x.sum(); }
  double value() const override { return nan_ ? std::nan("") : -sum_; }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> g) const override { g.setConstant(-1.0); }

 private:
  bool nan_;
  double sum_ = 0.0;
};

}  // namespace

TEST(SolverOutcome, CpuTimeLimit) {
  Problem p;
  buildHs071(p);
  SolverSettings s;
  s.max_cpu_time = 1e-3;
  // The process CPU clock ticks coarsely (often 1-10 ms): HS071 can converge before a tick is
  // recorded, so each iteration burns 5 ms of CPU to make the limit certain to be crossed.
  const auto burn = [](const IterationInfo&) {
    const std::clock_t start = std::clock();
    while (std::clock() - start < CLOCKS_PER_SEC / 200) {
    }
    return true;
  };
  const SolverResults r = solve(p, s, nullptr, burn);
  EXPECT_EQ(r.status, SolverStatus::TimeLimit) << r.message;
  EXPECT_FALSE(isSolved(r.status));
}

TEST(SolverOutcome, UnboundedProblemDiverges) {
  Problem p;
  p.addVariableSet(VariableSet("x", 2));
  p.addCostTerm(std::make_unique<LinearCost>());
  const SolverResults r = solve(p, SolverSettings{});
  EXPECT_EQ(r.status, SolverStatus::Diverging) << r.message;
  EXPECT_FALSE(isSolved(r.status));
}

TEST(SolverOutcome, NanObjectiveIsInvalidNumber) {
  Problem p;
  p.addVariableSet(VariableSet("x", 2));
  p.addCostTerm(std::make_unique<LinearCost>(true));
  const SolverResults r = solve(p, SolverSettings{});
  EXPECT_EQ(r.status, SolverStatus::InvalidNumber) << r.message;
  EXPECT_FALSE(isSolved(r.status));
}

TEST(SolverOutcome, AdaptiveMuAndIpoptDerivativeTestStillSolveHs071) {
  Problem p;
  buildHs071(p);
  SolverSettings s;
  s.mu_strategy = MuStrategy::Adaptive;
  s.derivative_test = "second-order";
  s.extra_options["derivative_test_print_all"] = "no";
  const SolverResults r = solve(p, s);
  ASSERT_EQ(r.status, SolverStatus::Solved) << r.message;
  EXPECT_NEAR(r.objective, 17.0140173, 1e-6);
}
