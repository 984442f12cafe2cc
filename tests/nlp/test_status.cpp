// Outcomes other than "solved": each IPOPT outcome reaches its SolverStatus, never reported solved.
#include <sys/resource.h>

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
  // IPOPT 3.11 measures max_cpu_time as the process's USER time (getrusage ru_utime), which the
  // kernel splits from the total by tick sampling: a burn timed by std::clock (user + system,
  // exact) could leave ru_utime behind on a loaded machine (1 failure in 100 runs, measured). Each
  // iteration therefore burns until IPOPT's own clock has moved by 5 ms.
  const auto user_seconds = [] {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_utime.tv_sec) + 1e-6 * static_cast<double>(usage.ru_utime.tv_usec);
  };
  const auto burn = [&user_seconds](const IterationInfo&) {
    const double start = user_seconds();
    while (user_seconds() - start < 5e-3) {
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
