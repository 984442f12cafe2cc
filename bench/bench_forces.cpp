// Force optimization, HRP-2 double support (paper Sec. V): 8 points, f~ of dimension 18, 20
// cubic control points per component (360 variables), 17 intervals, K = 5. Setup (Taylor
// expansion, affine force models, cost, initial point) and solve (IPOPT) per formulation; the
// motion is the test motion of tests/forces/scenarios.hpp (upper body moving in double support)
// at two friction coefficients: mu = 0.7 (constraints inactive at the optimum) and mu = 1.5x the
// smallest feasible one (constraints near active).
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/forces/scenarios.hpp"
#include "contacto/forces/force_nlp.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/nlp/solve.hpp"
#include "contacto/forces/friction_diagnosis.hpp"

namespace {

using namespace contacto;

const ForceOptimizationInput& baseInput(bool tight) {
  static const ForceOptimizationInput loose = testing::makeInput(testing::hrp2Spec());
  static const ForceOptimizationInput near = [] {
    testing::TestMotionOptions o;
    o.mu = 0.0151;  // 1.5 x max_t |F_xy| / F_z = 0.0101 for this motion
    return testing::makeInput(testing::hrp2Spec(), o);
  }();
  return tight ? near : loose;
}

ForceOptimizationInput input(ConstraintFormulation f, bool tight) {
  ForceOptimizationInput in = baseInput(tight);
  in.settings.formulation = f;
  in.settings.samples_per_interval = 3;
  in.solver.max_iterations = 500;
  return in;
}

void BM_ForceSetup(benchmark::State& state) {
  const ForceOptimizationInput in = input(ConstraintFormulation::ContinuousMin, false);
  for (auto _ : state) {
    ForceNlp nlp(in);
    benchmark::DoNotOptimize(nlp.initialPoint().data());
  }
}
BENCHMARK(BM_ForceSetup)->Unit(benchmark::kMillisecond);

// Cases: 0 continuous-min (exchange, the default), 1 continuous-min (direct rows, the paper's),
// 2 continuous-critical (exchange), 3 sampled (3 per interval), 4 hull.
void BM_ForceOptimize(benchmark::State& state) {
  const long c = state.range(0);
  const ConstraintFormulation f = c <= 1   ? ConstraintFormulation::ContinuousMin
                                  : c == 2 ? ConstraintFormulation::ContinuousCritical
                                  : c == 3 ? ConstraintFormulation::Sampled
                                           : ConstraintFormulation::Hull;
  const bool tight = state.range(1) != 0;
  ForceOptimizationInput in = input(f, tight);
  in.settings.strategy = c == 1 ? ContinuousStrategy::Direct : ContinuousStrategy::Exchange;
  double setup = 0, solve = 0;
  int iterations = 0, solved = 0, runs = 0, rounds = 0;
  for (auto _ : state) {
    const ForceOptimizationResult r = optimizeForces(in);
    setup += r.setup_time_s;
    solve += r.solve_time_s;
    iterations += r.solver.iterations;
    solved += nlp::isSolved(r.solver.status) ? 1 : 0;
    rounds += r.exchange_rounds;
    ++runs;
  }
  state.SetLabel(toString(f) + (c == 1 ? " direct" : c <= 2 ? " exchange" : "") + (tight ? " mu=0.0151" : " mu=0.7"));
  state.counters["ipopt_solves"] = static_cast<double>(rounds) / runs;
  state.counters["iterations"] = static_cast<double>(iterations) / runs;
  state.counters["setup_ms"] = 1e3 * setup / runs;
  state.counters["solve_ms"] = 1e3 * solve / runs;
  state.counters["ms_per_iter"] = iterations > 0 ? 1e3 * solve / iterations : 0.0;
  state.counters["solved"] = static_cast<double>(solved) / runs;
}
BENCHMARK(BM_ForceOptimize)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

// One callback round at the initial point: constraints + Jacobian, and the Hessian of the Lagrangian.
void BM_ForceCallbacks(benchmark::State& state) {
  const ForceOptimizationInput in = input(ConstraintFormulation::ContinuousMin, false);
  ForceNlp nlp(in);
  nlp::Problem& p = nlp.problem();
  const Eigen::VectorXd x = nlp.initialPoint();
  const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(p.numConstraints(), 0.1);
  Eigen::VectorXd jac(p.jacobianNonZeros()), hess(p.hessianNonZeros());
  for (auto _ : state) {
    p.setVariables(x);
    p.jacobianValues(jac);
    if (state.range(0)) p.hessianValues(1.0, lambda, hess);
    benchmark::DoNotOptimize(hess.data());
  }
  state.SetLabel(state.range(0) ? "setVariables + Jacobian + Hessian" : "setVariables + Jacobian");
}
BENCHMARK(BM_ForceCallbacks)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

// The shipped sways (examples/hrp2_sway.yaml, jvrc1_sway.yaml: 4 s, 40 intervals, friction really
// used), setup + solve as `contacto solve` runs them (motion generated once, outside the timing).
// Arg 0: hrp2_sway, 1: jvrc1_sway. The scenarios' solver.max_iterations (500) is IPOPT's.
const ForceOptimizationInput& swayInput(long which) {
  static const ForceOptimizationInput hrp2 =
      io::buildScenarioProblem(io::loadScenario(std::string(CONTACTO_SOURCE_DATA_DIR) + "/../examples/hrp2_sway.yaml"))
          .input;
  static const ForceOptimizationInput jvrc1 =
      io::buildScenarioProblem(io::loadScenario(std::string(CONTACTO_SOURCE_DATA_DIR) + "/../examples/jvrc1_sway.yaml"))
          .input;
  return which == 0 ? hrp2 : jvrc1;
}

void BM_ForceSway(benchmark::State& state) {
  ForceOptimizationInput in = swayInput(state.range(0));
  in.settings.exchange_by_ipopt = state.range(1) != 0;
  double setup = 0, solve = 0;
  int iterations = 0, solved = 0, runs = 0, rounds = 0;
  for (auto _ : state) {
    const ForceOptimizationResult r = optimizeForces(in);
    setup += r.setup_time_s;
    solve += r.solve_time_s;
    iterations += r.solver.iterations;
    solved += nlp::isSolved(r.solver.status) ? 1 : 0;
    rounds += r.exchange_rounds;
    ++runs;
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "hrp2_sway" : "jvrc1_sway") +
                 (state.range(1) ? " ipopt rounds" : " active-set rounds"));
  state.counters["rounds"] = static_cast<double>(rounds) / runs;
  state.counters["iterations"] = static_cast<double>(iterations) / runs;
  state.counters["setup_ms"] = 1e3 * setup / runs;
  state.counters["solve_ms"] = 1e3 * solve / runs;
  state.counters["solved"] = static_cast<double>(solved) / runs;
}
BENCHMARK(BM_ForceSway)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
// The per-instant friction diagnosis (forces/friction_diagnosis.hpp) of the same motion at 1 kHz:
// d_f and the contact points at every sample and interval end (the exact evaluator), mu*(t) by
// the LP solver warm-started along the motion, the golden-section refinement of interior maxima.
void BM_DiagnoseFriction(benchmark::State& state) {
  const contacto::ForceOptimizationInput& in = baseInput(false);
  std::vector<double> times;
  const double t0 = in.motion.t0(), t1 = in.motion.t1();
  const long n = static_cast<long>(std::round((t1 - t0) * 1000.0));
  for (long i = 0; i <= n; ++i) times.push_back(t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(n));
  std::size_t instants = 0;
  long lps = 0;
  for (auto _ : state) {
    const contacto::FrictionDiagnosis d = contacto::diagnoseFriction(in, times);
    instants = d.instants.size();
    lps = d.linear_programs;
    benchmark::DoNotOptimize(d.max_instant_mu);
  }
  state.counters["instants"] = static_cast<double>(instants);
  state.counters["LPs_per_instant"] = static_cast<double>(lps) / static_cast<double>(instants);
}
BENCHMARK(BM_DiagnoseFriction)->Unit(benchmark::kMillisecond);
