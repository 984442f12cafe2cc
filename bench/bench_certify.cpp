// The certificate (issue 15, docs/certificate.md): certification of a solved scenario, as
// `contacto certify` runs it (the solve happens once, outside the timing). Targets: the
// flagship (examples/hrp2_double_support.yaml, 17 intervals) <= 50 ms, the 4 s sway
// (examples/hrp2_sway.yaml, 40 intervals) <= 500 ms. Also the interval arithmetic itself, and the
// certificate of a trajectory-optimization run (examples/hrp2_squat_trajopt.yaml: its solve takes
// minutes, so the benchmark reads a stored `contacto solve` output folder named by the environment
// variable CONTACTO_BENCH_SQUAT_DIR, and is skipped without it): the contact part and the four
// trajectory families (joint position / velocity / torque limits, contact drift), as
// `contacto certify DIR` runs them (the loading outside the timing).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "contacto/certify/contact_certificate.hpp"
#include "contacto/certify/trajectory_certificate.hpp"
#include "contacto/io/certify_outputs.hpp"
#include "contacto/io/solution_folder.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/taylor/interval.hpp"
#include "contacto/taylor/jet.hpp"

namespace {

using namespace contacto;

struct SolvedScenario {
  io::ScenarioProblem problem;
  ForceOptimizationResult result;
};

const SolvedScenario& solved(const std::string& name) {
  static std::map<std::string, SolvedScenario> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const std::filesystem::path file =
        std::filesystem::path(CONTACTO_SOURCE_DATA_DIR) / ".." / "examples" / (name + ".yaml");
    const io::Scenario sc = io::loadScenario(file);
    io::ScenarioProblem problem = io::buildScenarioProblem(sc);
    ForceOptimizationResult result = optimizeForces(problem.input);
    it = cache.emplace(name, SolvedScenario{std::move(problem), std::move(result)}).first;
  }
  return it->second;
}

void certifyScenario(benchmark::State& state, const std::string& name, int order) {
  const SolvedScenario& s = solved(name);
  certify::ContactCertificateSettings settings;
  settings.certify.order = order;
  certify::ContactCertificate c;
  for (auto _ : state) {
    c = certify::certifyContactForces(s.problem.input, s.result.force_spline, s.result.intervals, settings);
    benchmark::DoNotOptimize(c);
  }
  state.counters["certified"] = c.verdict == certify::Verdict::Certified ? 1 : 0;
  state.counters["intervals"] = static_cast<double>(c.functions.intervals.size());
  state.counters["pieces"] = c.functions.pieces;
  state.counters["depth"] = c.functions.depth_used;
  state.counters["cone_bound_mN"] = 1e3 * c.min_cone_margin_bound;
  state.counters["sampled_mN"] = 1e3 * c.sampled_min_cone_margin;
}

void BM_Certify_Hrp2DoubleSupport(benchmark::State& state) {
  certifyScenario(state, "hrp2_double_support", static_cast<int>(state.range(0)));
}
void BM_Certify_Hrp2Sway(benchmark::State& state) { certifyScenario(state, "hrp2_sway", static_cast<int>(state.range(0))); }

/// The squat run's folder, loaded once (nullptr without CONTACTO_BENCH_SQUAT_DIR).
const io::SolutionFolder* squatRun() {
  static const std::unique_ptr<io::SolutionFolder> folder = []() -> std::unique_ptr<io::SolutionFolder> {
    const char* dir = std::getenv("CONTACTO_BENCH_SQUAT_DIR");
    if (dir == nullptr || *dir == '\0') return nullptr;
    return std::make_unique<io::SolutionFolder>(io::loadSolutionFolder(dir));
  }();
  return folder.get();
}

void BM_Certify_Hrp2SquatTrajoptContact(benchmark::State& state) {
  const io::SolutionFolder* f = squatRun();
  if (f == nullptr) {
    state.SkipWithError("set CONTACTO_BENCH_SQUAT_DIR to a `contacto solve examples/hrp2_squat_trajopt.yaml` output");
    return;
  }
  certify::ContactCertificateSettings settings = io::certifySettings(f->scenario.certify);
  settings.certify.order = static_cast<int>(state.range(0));
  certify::ContactCertificate c;
  for (auto _ : state) {
    c = certify::certifyContactForces(f->input, f->force_spline, f->intervals, settings);
    benchmark::DoNotOptimize(c);
  }
  state.counters["certified"] = c.verdict == certify::Verdict::Certified ? 1 : 0;
  state.counters["pieces"] = c.functions.pieces;
  state.counters["cone_bound_N"] = c.min_cone_margin_bound;
}

/// range(0): K; range(1): -1 all four families, else one (TrajectoryFamily order).
void BM_Certify_Hrp2SquatTrajoptFamilies(benchmark::State& state) {
  const io::SolutionFolder* f = squatRun();
  if (f == nullptr) {
    state.SkipWithError("set CONTACTO_BENCH_SQUAT_DIR to a `contacto solve examples/hrp2_squat_trajopt.yaml` output");
    return;
  }
  certify::TrajectoryLimits limits = *io::trajectoryLimits(f->scenario);
  const int only = static_cast<int>(state.range(1));
  if (only >= 0) {
    limits.positions = only == 0;
    limits.velocities = only == 1;
    limits.torques = only == 2;
    if (only != 3) limits.drift_tolerance = 0.0;
  }
  certify::CertifySettings settings = io::certifySettings(f->scenario.certify).certify;
  settings.order = static_cast<int>(state.range(0));
  certify::TrajectoryCertificate c;
  for (auto _ : state) {
    c = certify::certifyTrajectory(f->input, f->force_spline, f->intervals, limits, settings);
    benchmark::DoNotOptimize(c);
  }
  state.counters["certified"] = c.verdict == certify::Verdict::Certified ? 1 : 0;
  int pieces = 0;
  for (const auto& fc : c.families) pieces += fc.functions.pieces;
  state.counters["pieces"] = pieces;
}

void BM_IntervalMultiply(benchmark::State& state) {
  Interval a(0.3, 0.31), b(-0.2, 0.7);
  for (auto _ : state) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    Interval c = a * b;
    benchmark::DoNotOptimize(c);
  }
}

void BM_IntervalSinCos(benchmark::State& state) {
  Interval a(0.3, 0.31), s, c;
  for (auto _ : state) {
    benchmark::DoNotOptimize(a);
    scalarSinCos(a, s, c);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c);
  }
}

template <int K>
void BM_IntervalJetMultiply(benchmark::State& state) {
  Jet<K, Interval> a, b;
  for (int j = 0; j <= K; ++j) {
    a[j] = Interval(1.0 + 0.1 * j, 1.01 + 0.1 * j);
    b[j] = Interval(-0.5 + 0.1 * j, -0.49 + 0.1 * j);
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    auto c = a * b;
    benchmark::DoNotOptimize(c);
  }
}

}  // namespace

BENCHMARK(BM_Certify_Hrp2DoubleSupport)->Arg(3)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Certify_Hrp2Sway)->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Certify_Hrp2SquatTrajoptContact)->Arg(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Certify_Hrp2SquatTrajoptFamilies)
    ->Args({5, -1})
    ->Args({5, 0})
    ->Args({5, 1})
    ->Args({5, 2})
    ->Args({5, 3})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IntervalMultiply);
BENCHMARK(BM_IntervalSinCos);
BENCHMARK_TEMPLATE(BM_IntervalJetMultiply, 5);
BENCHMARK_TEMPLATE(BM_IntervalJetMultiply, 6);
