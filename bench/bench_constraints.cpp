// constraints layer: 176 intervals (the paper's double-support size) of order K = 5 with Jacobian
// rows of 20 nonzeros, values + Jacobians, per formulation (target <= 50 us for continuous-min).
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "contacto/constraints/formulation.hpp"

namespace {

constexpr int kIntervals = 176, kOrder = 5, kNonzeros = 20;

struct Problem {
  std::vector<std::vector<double>> coef;
  std::vector<Eigen::MatrixXd> dcoef;
  Problem() {
    std::mt19937 rng(9);
    std::normal_distribution<double> N(0.0, 1.0);
    for (int i = 0; i < kIntervals; ++i) {
      std::vector<double> c(kOrder + 1);
      for (int j = 0; j <= kOrder; ++j) c[j] = N(rng) * std::pow(3.0, j);  // Taylor-like on [-0.1, 0.1]
      coef.push_back(c);
      dcoef.push_back(Eigen::MatrixXd::Random(kOrder + 1, kNonzeros));
    }
  }
};

void run(benchmark::State& state, contacto::ConstraintFormulation kind) {
  const Problem p;
  const auto f = contacto::constraints::makeFormulation({kind, kOrder, 5});
  auto w = f->makeWeights();
  const int nc = f->constraintsPerInterval();
  std::vector<double> values(kIntervals * nc), jac(kIntervals * nc * kNonzeros);
  for (auto _ : state) {
    for (int i = 0; i < kIntervals; ++i)
      f->evaluate(-0.1, 0.1, p.coef[i], p.dcoef[i], std::span<double>(values.data() + i * nc, nc),
                  std::span<double>(jac.data() + i * nc * kNonzeros, nc * kNonzeros), w);
    benchmark::DoNotOptimize(values.data());
    benchmark::DoNotOptimize(jac.data());
  }
  state.counters["constraints"] = kIntervals * nc;
}

void BM_Constraints176ContinuousMin(benchmark::State& s) { run(s, contacto::ConstraintFormulation::ContinuousMin); }
void BM_Constraints176ContinuousCritical(benchmark::State& s) {
  run(s, contacto::ConstraintFormulation::ContinuousCritical);
}
void BM_Constraints176Sampled5(benchmark::State& s) { run(s, contacto::ConstraintFormulation::Sampled); }
void BM_Constraints176Hull(benchmark::State& s) { run(s, contacto::ConstraintFormulation::Hull); }
BENCHMARK(BM_Constraints176ContinuousMin)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Constraints176ContinuousCritical)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Constraints176Sampled5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Constraints176Hull)->Unit(benchmark::kMicrosecond);

}  // namespace
