// poly layer: minimum and argmin of a degree-5 polynomial on an interval (target <= 150 ns).
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "contacto/poly/bernstein.hpp"
#include "contacto/poly/interval_minimum.hpp"
#include "contacto/poly/roots.hpp"

namespace {

// A pool of Taylor-like degree-5 polynomials on [-h, h] (h = 0.1, the paper's 0.2 s intervals),
// cycled so the branch predictor does not learn one case.
std::vector<std::vector<double>> pool(int degree, int count) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<std::vector<double>> ps(count, std::vector<double>(degree + 1));
  for (auto& p : ps)
    for (int j = 0; j <= degree; ++j) p[j] = N(rng) * std::pow(3.0, j);
  return ps;
}

void BM_PolyIntervalMinimumDegree5(benchmark::State& state) {
  const auto ps = pool(5, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto m = contacto::poly::intervalMinimum(ps[i++ & 255], -0.1, 0.1);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_PolyIntervalMinimumDegree5);

void BM_PolyRealRootsQuartic(benchmark::State& state) {
  const auto ps = pool(4, 256);
  double out[4];
  std::size_t i = 0;
  for (auto _ : state) {
    const int k = contacto::poly::realRoots(ps[i++ & 255], out);
    benchmark::DoNotOptimize(k);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_PolyRealRootsQuartic);

void BM_PolyIntervalMinimumDegree7(benchmark::State& state) {
  const auto ps = pool(7, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto m = contacto::poly::intervalMinimum(ps[i++ & 255], -0.1, 0.1);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_PolyIntervalMinimumDegree7);

void BM_PolyBernsteinDegree5(benchmark::State& state) {
  const auto ps = pool(5, 256);
  double out[6];
  std::size_t i = 0;
  for (auto _ : state) {
    contacto::poly::bernsteinCoefficients(ps[i++ & 255], -0.1, 0.1, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_PolyBernsteinDegree5);

}  // namespace
