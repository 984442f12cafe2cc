// Benchmarks of the contact layer: FED-compatible parametrization setup (QR) and evaluation.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "contacto/contact/fed_parametrization.hpp"

namespace {

// HRP-2 double support at half-sitting: right sole (root) and left sole corners, world frame.
Eigen::Matrix3Xd rootCorners() {
  Eigen::Matrix3Xd p(3, 4);
  p << -0.1, 0.13, 0.13, -0.1, -0.135, -0.135, -0.004, -0.004, 0, 0, 0, 0;
  return p;
}
Eigen::Matrix3Xd movingCorners() {
  Eigen::Matrix3Xd p(3, 4);
  p << -0.1, 0.13, 0.13, -0.1, 0.004, 0.004, 0.135, 0.135, 0, 0, 0, 0;
  return p;
}

void BM_FedSetup8Points(benchmark::State& state) {
  const Eigen::Matrix3Xd root = rootCorners();
  for (auto _ : state) {
    contacto::FedParametrization fed(root, 4);
    benchmark::DoNotOptimize(fed.rootParticular().data());
  }
}
BENCHMARK(BM_FedSetup8Points);

void BM_FedForces8PointsDouble(benchmark::State& state) {
  const contacto::FedParametrization fed(rootCorners(), 4);
  const Eigen::Matrix3Xd moving = movingCorners();
  Eigen::Matrix<double, 6, 1> d;
  d << 1.0, -2.0, 550.0, 3.0, -4.0, 0.5;
  const Eigen::VectorXd ft = Eigen::VectorXd::LinSpaced(fed.reducedDimension(), -50.0, 80.0);
  Eigen::VectorXd f(fed.forceDimension());
  for (auto _ : state) {
    fed.forces(d, moving, ft, f);
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FedForces8PointsDouble);

}  // namespace
