// Benchmarks of the contact layer: FED-compatible parametrization setup (QR) and evaluation;
// the per-instant smallest friction coefficient.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/contact/instant_friction.hpp"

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

#include "contacto/taylor/jet.hpp"

namespace {

void BM_FedForces8PointsJet5(benchmark::State& state) {
  using J = contacto::Jet<5>;
  const contacto::FedParametrization fed(rootCorners(), 4);
  const Eigen::Matrix3Xd movingD = movingCorners();
  Eigen::Matrix<J, 3, Eigen::Dynamic> moving(3, 4);
  Eigen::Matrix<J, 6, 1> d;
  Eigen::Matrix<J, Eigen::Dynamic, 1> ft(fed.reducedDimension()), f(fed.forceDimension());
  for (int k = 0; k < 4; ++k)
    for (int a = 0; a < 3; ++a) {
      moving(a, k) = J(movingD(a, k));
      for (int j = 1; j <= 5; ++j) moving(a, k)[j] = 0.01 / j;
    }
  for (int c = 0; c < 6; ++c)
    for (int j = 0; j <= 5; ++j) d(c)[j] = (c == 2 && j == 0 ? 550.0 : 3.0 / (j + 1 + c));
  for (Eigen::Index i = 0; i < ft.size(); ++i)
    for (int j = 0; j <= 5; ++j) ft(i)[j] = 10.0 * (i % 7) - 20.0 + j;
  for (auto _ : state) {
    fed.forces(d, moving, ft, f);
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FedForces8PointsJet5);

}  // namespace

#include "contacto/contact/friction.hpp"

namespace {

void BM_FedNullSpaceMatrix8PointsDouble(benchmark::State& state) {
  const contacto::FedParametrization fed(rootCorners(), 4);
  const Eigen::Matrix3Xd moving = movingCorners();
  Eigen::MatrixXd Z(fed.forceDimension(), fed.reducedDimension());
  for (auto _ : state) {
    fed.nullSpaceMatrix(moving, Z);
    benchmark::DoNotOptimize(Z.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FedNullSpaceMatrix8PointsDouble);

void BM_FrictionCone8PointsJet5(benchmark::State& state) {
  using J = contacto::Jet<5>;
  Eigen::Matrix<J, 24, 1> f;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j <= 5; ++j) f(i)[j] = (i % 3 == 2 ? 70.0 : 5.0) / (j + 1) + i;
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  Eigen::Matrix<J, 8, 1> g;
  for (auto _ : state) {
    for (int k = 0; k < 8; ++k) g(k) = contacto::coneFunction(0.7, n, f.segment<3>(3 * k));
    benchmark::DoNotOptimize(g.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FrictionCone8PointsJet5);

}  // namespace

// The per-instant smallest friction coefficient (contact/instant_friction.hpp): HRP-2 double
// support corners (8 points), a smooth 4 s wrench sequence (a lateral sway with tangential forces
// and a yaw moment, centre of pressure inside the support), N instants solved in time order (warm
// start across instants) per iteration; and one instant solved cold.
namespace {
Eigen::Matrix<double, 6, 1> swayWrench(double t) {
  const Eigen::Vector3d F(40 * std::sin(3 * t), 30 * std::cos(2 * t), 550 + 50 * std::sin(5 * t));
  const Eigen::Vector3d p(0.015 + 0.03 * std::sin(t), 0.08 * std::sin(1.5 * t), 0.8);
  Eigen::Matrix<double, 6, 1> d;
  d << F, p.cross(F) + Eigen::Vector3d(0, 0, 6 * std::sin(4 * t));
  return d;
}
contacto::InstantContacts doubleSupport() {
  contacto::InstantContacts c;
  c.positions.resize(3, 8);
  c.positions << rootCorners(), movingCorners();
  c.normals = Eigen::Matrix3Xd::Zero(3, 8);
  c.normals.row(2).setOnes();
  return c;
}
}  // namespace

void BM_InstantFrictionSequence(benchmark::State& state) {
  const contacto::InstantContacts c = doubleSupport();
  const long n = state.range(0);
  std::vector<Eigen::Matrix<double, 6, 1>> wrenches;
  for (long i = 0; i < n; ++i) wrenches.push_back(swayWrench(4.0 * static_cast<double>(i) / static_cast<double>(n)));
  contacto::InstantFrictionSolver solver;
  long lps = 0, pivots = 0, bounded = 0;
  for (auto _ : state) {
    solver.resetWarmStart();
    for (const auto& d : wrenches) {
      const contacto::InstantFrictionResult& r = solver.solve(c, d);
      lps += r.rounds;
      pivots += r.pivots;
      bounded += r.status == contacto::InstantFrictionStatus::Bounded;
      benchmark::DoNotOptimize(r.mu);
    }
  }
  const double instants = static_cast<double>(state.iterations()) * static_cast<double>(n);
  state.counters["LPs_per_instant"] = static_cast<double>(lps) / instants;
  state.counters["pivots_per_instant"] = static_cast<double>(pivots) / instants;
  state.counters["bounded_fraction"] = static_cast<double>(bounded) / instants;
}
BENCHMARK(BM_InstantFrictionSequence)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_InstantFrictionCold(benchmark::State& state) {
  const contacto::InstantContacts c = doubleSupport();
  const Eigen::Matrix<double, 6, 1> d = swayWrench(0.7);
  contacto::InstantFrictionSolver solver;
  for (auto _ : state) {
    solver.resetWarmStart();
    benchmark::DoNotOptimize(solver.solve(c, d).mu);
  }
}
BENCHMARK(BM_InstantFrictionCold)->Unit(benchmark::kMicrosecond);
