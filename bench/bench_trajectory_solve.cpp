// Whole trajectory-optimization solves (issue 12's speed targets, docs/benchmarks.md "Whole
// trajectory solves"): the shipped motion.optimized examples, setup + solve as `contacto solve`
// runs them (io::solveOptimizedMotion: the model, the TrajectorySetup, every exchange round and
// scan), without the outputs and the dense check. The scenario file is read outside the timing.
// Targets: HRP-2 and JVRC-1 squats <= 2 s, the fast squat and the sway repair <= 10 s of CPU on
// one core. Each solve takes seconds: one iteration per repetition, e.g.
//   taskset -c 1 ./build/bench/contacto_bench --benchmark_filter=BM_TrajSolve --benchmark_repetitions=3
// The counters say what was solved (a solve that is not Solved is reported as an error).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "contacto/io/scenario.hpp"
#include "contacto/io/trajectory_run.hpp"
#include "contacto/nlp/solver_status.hpp"

namespace {

using namespace contacto;

void solveExample(benchmark::State& state, const std::string& name) {
  const std::filesystem::path file =
      std::filesystem::path(CONTACTO_SOURCE_DATA_DIR) / ".." / "examples" / (name + ".yaml");
  const io::Scenario scenario = io::loadScenario(file);
  io::TrajectoryRun run;
  for (auto _ : state) {
    run = io::solveOptimizedMotion(scenario);
    benchmark::DoNotOptimize(run.trajectory.exchange.x.data());
  }
  const sip::ExchangeResult& e = run.trajectory.exchange;
  if (!nlp::isSolved(e.solver.status)) {
    state.SkipWithError(("not solved: " + e.solver.message).c_str());
    return;
  }
  state.counters["rounds"] = e.rounds;
  state.counters["iterations"] = e.solver.iterations;
  state.counters["objective"] = e.solver.objective;
  state.counters["duration_s"] = run.trajectory.duration;
}

void BM_TrajSolve_Hrp2Squat(benchmark::State& state) { solveExample(state, "hrp2_squat_trajopt"); }
void BM_TrajSolve_Jvrc1Squat(benchmark::State& state) { solveExample(state, "jvrc1_squat_trajopt"); }
void BM_TrajSolve_Hrp2FastSquat(benchmark::State& state) { solveExample(state, "hrp2_fast_squat_trajopt"); }
void BM_TrajSolve_Hrp2SwayRepair(benchmark::State& state) { solveExample(state, "hrp2_sway_repair"); }

}  // namespace

BENCHMARK(BM_TrajSolve_Hrp2Squat)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrajSolve_Jvrc1Squat)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrajSolve_Hrp2FastSquat)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrajSolve_Hrp2SwayRepair)->Iterations(1)->Unit(benchmark::kMillisecond);
