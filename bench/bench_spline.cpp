// B-spline evaluation at the size of an HRP-2 joint trajectory: 30 joints, degree 5,
// 20 control points on [0, 4] s.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "contacto/spline/bspline.hpp"

namespace {

contacto::BSpline hrp2Trajectory() {
  const int p = 5, n = 20, d = 30;
  Eigen::MatrixXd P(d, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < d; ++i) P(i, j) = 0.3 * std::sin(0.7 * i + 0.45 * j);
  return contacto::BSpline(p, contacto::BSpline::clampedUniformKnots(p, n, 0.0, 4.0), P);
}

/// Sweep times so that span search and branches see varying input.
double nextTime(double& t) {
  t += 0.0137;
  if (t > 4.0) t -= 4.0;
  return t;
}

void BM_BSplineEvaluateDeBoor(benchmark::State& state) {
  const auto s = hrp2Trajectory();
  const int r = static_cast<int>(state.range(0));
  double t = 0.0;
  for (auto _ : state) {
    Eigen::VectorXd v = s.evaluate(nextTime(t), r);
    benchmark::DoNotOptimize(v.data());
  }
}

void BM_BSplineEvaluateInto(benchmark::State& state) {
  const auto s = hrp2Trajectory();
  const int r = static_cast<int>(state.range(0));
  Eigen::VectorXd out(s.dimension());
  double t = 0.0;
  for (auto _ : state) {
    s.evaluate(nextTime(t), r, out);
    benchmark::DoNotOptimize(out.data());
  }
}

void BM_BSplineBasisFunctions(benchmark::State& state) {
  const auto s = hrp2Trajectory();
  const int r = static_cast<int>(state.range(0));
  Eigen::VectorXd values(s.degree() + 1);
  int first = 0;
  double t = 0.0;
  for (auto _ : state) {
    s.basisFunctions(nextTime(t), r, first, values);
    benchmark::DoNotOptimize(values.data());
    benchmark::DoNotOptimize(first);
  }
}

void BM_BSplineSpanPolynomialMatrix(benchmark::State& state) {
  const auto s = hrp2Trajectory();
  double t = 0.0;
  for (auto _ : state) {
    const double tc = nextTime(t);
    Eigen::MatrixXd M = s.spanPolynomialMatrix(s.findSpan(tc), tc);
    benchmark::DoNotOptimize(M.data());
  }
}

void BM_BSplineSpanPolynomial(benchmark::State& state) {
  const auto s = hrp2Trajectory();
  double t = 0.0;
  for (auto _ : state) {
    const double tc = nextTime(t);
    Eigen::MatrixXd C = s.spanPolynomial(s.findSpan(tc), tc);
    benchmark::DoNotOptimize(C.data());
  }
}

void BM_BSplineSpanPolynomialInto(benchmark::State& state) {
  const auto s = hrp2Trajectory();
  Eigen::MatrixXd C(s.dimension(), s.degree() + 1);
  double t = 0.0;
  for (auto _ : state) {
    const double tc = nextTime(t);
    s.spanPolynomial(s.findSpan(tc), tc, C);
    benchmark::DoNotOptimize(C.data());
  }
}

}  // namespace

BENCHMARK(BM_BSplineEvaluateDeBoor)->Arg(0)->Arg(2);
BENCHMARK(BM_BSplineEvaluateInto)->Arg(0)->Arg(2);
BENCHMARK(BM_BSplineBasisFunctions)->Arg(0)->Arg(2);
BENCHMARK(BM_BSplineSpanPolynomialMatrix);
BENCHMARK(BM_BSplineSpanPolynomial);
BENCHMARK(BM_BSplineSpanPolynomialInto);
