// nlp layer: IPOPT solve times of HS071 and of a sparse QP the size of the paper's double-support
// problem (360 variables, 176 constraints).
#include <ctime>
#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/nlp/test_problems.hpp"
#include "contacto/nlp/solve.hpp"

namespace {

using namespace contacto::nlp;
using contacto::nlp::testing::buildSparseQp;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Per-solve IPOPT iterations and time per iteration, wall (solve_time_s) and CPU (this thread:
// IPOPT, MUMPS and the reference BLAS run single-threaded). The machine is shared, so CPU time is
// the stable figure.
struct SolveRun {
  SolverResults results;
  double cpu_s = 0;
};

SolveRun timedSolve(Problem& p) {
  const double t0 = threadCpuSeconds();
  SolveRun run{solve(p, SolverSettings{}), 0.0};
  run.cpu_s = threadCpuSeconds() - t0;
  return run;
}

void reportSolve(benchmark::State& state, const std::vector<SolveRun>& runs) {
  double wall = 0, cpu = 0, iters = 0;
  for (const auto& r : runs) {
    if (!isSolved(r.results.status)) state.SkipWithError("not solved");
    wall += r.results.solve_time_s;
    cpu += r.cpu_s;
    iters += r.results.iterations;
  }
  state.counters["iterations"] = iters / static_cast<double>(runs.size());
  state.counters["wall_us_per_iter"] = 1e6 * wall / iters;
  state.counters["cpu_us_per_iter"] = 1e6 * cpu / iters;
}

void BM_NlpHs071Solve(benchmark::State& state) {
  std::vector<SolveRun> runs;
  for (auto _ : state) {
    Problem p;
    testing::buildHs071(p);
    runs.push_back(timedSolve(p));
  }
  reportSolve(state, runs);
}
BENCHMARK(BM_NlpHs071Solve)->Unit(benchmark::kMillisecond);

// Setup (building and finalizing the problem) plus solve; state.range(0) variables, range(1) rows.
void BM_NlpSparseQpSolve(benchmark::State& state) {
  std::vector<SolveRun> runs;
  for (auto _ : state) {
    Problem p;
    buildSparseQp(p, state.range(0), state.range(1));
    runs.push_back(timedSolve(p));
  }
  reportSolve(state, runs);
}
BENCHMARK(BM_NlpSparseQpSolve)->Args({400, 200})->Args({360, 176})->Unit(benchmark::kMillisecond);

// One full set of IPOPT callbacks' evaluations on the 400 x 200 QP (new x, f, grad, g, J, H).
void BM_NlpSparseQpEvaluate(benchmark::State& state) {
  Problem p;
  buildSparseQp(p, 400, 200);
  p.finalize();
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(400, -1, 1), grad(400), g(200), jac(p.jacobianNonZeros()),
                  hess(p.hessianNonZeros()), lambda = Eigen::VectorXd::Ones(200);
  for (auto _ : state) {
    x[0] += 1e-12;
    p.setVariables(x);
    benchmark::DoNotOptimize(p.objective());
    p.gradient(grad);
    p.constraints(g);
    p.jacobianValues(jac);
    p.hessianValues(1.0, lambda, hess);
    benchmark::DoNotOptimize(hess.data());
  }
}
BENCHMARK(BM_NlpSparseQpEvaluate)->Unit(benchmark::kMicrosecond);

}  // namespace
