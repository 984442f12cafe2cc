// Jet<K> arithmetic: the cost of one operation at the orders the model layer uses
// (K = 5 for constraints, K = 7 for the joint trajectory entering with K + 2).
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "contacto/taylor/jet.hpp"

namespace {

template <int K>
contacto::Jet<K> sampleJet(double shift) {
  contacto::Jet<K> x;
  for (int j = 0; j <= K; ++j) x[j] = 1.0 + shift + 0.1 * j;
  return x;
}

template <int K>
void BM_JetMultiply(benchmark::State& state) {
  auto a = sampleJet<K>(0.3), b = sampleJet<K>(-0.2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    auto c = a * b;
    benchmark::DoNotOptimize(c);
  }
}

template <int K>
void BM_JetDivide(benchmark::State& state) {
  auto a = sampleJet<K>(0.3), b = sampleJet<K>(-0.2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    auto c = a / b;
    benchmark::DoNotOptimize(c);
  }
}

template <int K>
void BM_JetSinCos(benchmark::State& state) {
  auto a = sampleJet<K>(0.3);
  contacto::Jet<K> s, c;
  for (auto _ : state) {
    benchmark::DoNotOptimize(a);
    sincos(a, s, c);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c);
  }
}

template <int K>
void BM_JetMatrix3Product(benchmark::State& state) {
  using M = Eigen::Matrix<contacto::Jet<K>, 3, 3>;
  M A, B;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      A(i, j) = sampleJet<K>(0.1 * i - 0.05 * j);
      B(i, j) = sampleJet<K>(-0.1 * j + 0.02 * i);
    }
  for (auto _ : state) {
    benchmark::DoNotOptimize(A);
    benchmark::DoNotOptimize(B);
    M C = A * B;
    benchmark::DoNotOptimize(C);
  }
}

}  // namespace

BENCHMARK_TEMPLATE(BM_JetMultiply, 5);
BENCHMARK_TEMPLATE(BM_JetMultiply, 7);
BENCHMARK_TEMPLATE(BM_JetDivide, 5);
BENCHMARK_TEMPLATE(BM_JetDivide, 7);
BENCHMARK_TEMPLATE(BM_JetSinCos, 5);
BENCHMARK_TEMPLATE(BM_JetSinCos, 7);
BENCHMARK_TEMPLATE(BM_JetMatrix3Product, 5);
BENCHMARK_TEMPLATE(BM_JetMatrix3Product, 7);
