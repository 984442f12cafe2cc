// Model layer benchmarks (HRP-2): d_f at one instant in double; see docs/benchmarks.md "## model".
#include <benchmark/benchmark.h>

#include <string>

#include "contacto/model/dynamics.hpp"
#include "contacto/model/expansion.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"

namespace {
std::string robotFile(const std::string& robot, const std::string& file) {
  return std::string(CONTACTO_SOURCE_DATA_DIR) + "/robots/" + robot + "/" + file;
}

void BM_Model_Hrp2NewtonEulerWrenchDouble(benchmark::State& state) {
  using namespace contacto;
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  Data<double> d(m);
  const FixedRoot root(m, "RLEG_LINK5", Eigen::Isometry3d::Identity());
  const Eigen::VectorXd q = q0 + 0.1 * Eigen::VectorXd::Random(m.nq());
  const Eigen::VectorXd qd = Eigen::VectorXd::Random(m.nq());
  const Eigen::VectorXd qdd = Eigen::VectorXd::Random(m.nq());
  for (auto _ : state) {
    Vector6<double> w = newtonEulerWrench(m, root, d, q, qd, qdd);
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_Model_Hrp2NewtonEulerWrenchDouble);

void BM_Model_Hrp2ForwardKinematicsDouble(benchmark::State& state) {
  using namespace contacto;
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  Data<double> d(m);
  const FixedRoot root(m, "RLEG_LINK5", Eigen::Isometry3d::Identity());
  for (auto _ : state) {
    forwardKinematics(m, root, d, q);
    benchmark::DoNotOptimize(d.translation.data());
  }
}
BENCHMARK(BM_Model_Hrp2ForwardKinematicsDouble);
void BM_Model_Hrp2ExpansionOrder5Wrench8Points(benchmark::State& state) {
  using namespace contacto;
  constexpr int K = 5;
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  const FixedRoot root(m, "RLEG_LINK5", Eigen::Isometry3d::Identity());
  Eigen::MatrixXd c = 0.1 * Eigen::MatrixXd::Random(m.nq(), K + 3);
  c.col(0) += q0;
  std::vector<LinkPoint> pts;
  for (const char* foot : {"RLEG_LINK5", "LLEG_LINK5"})
    for (double x : {-0.1, 0.13})
      for (double y : {-0.075, 0.056}) pts.push_back(m.linkPoint(foot, Eigen::Vector3d(x, y, -0.105)));
  DataJet<K> d(m);
  IntervalExpansion<K> out;
  for (auto _ : state) {
    expandOnInterval<K>(m, root, d, c, pts, out);
    benchmark::DoNotOptimize(out.wrench.data());
  }
}
BENCHMARK(BM_Model_Hrp2ExpansionOrder5Wrench8Points);

void BM_Model_Hrp2ExpansionOrder5FromBSpline(benchmark::State& state) {
  // Same, from a quintic joint B-spline (span polynomial re-centred at t_mid included).
  using namespace contacto;
  constexpr int K = 5;
  const Model m = Model::fromUrdfFile(robotFile("hrp2", "hrp2.urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile("hrp2", "halfsitting.yaml"));
  const FixedRoot root(m, "RLEG_LINK5", Eigen::Isometry3d::Identity());
  const int degree = 5, n = 12;
  Eigen::MatrixXd P = 0.1 * Eigen::MatrixXd::Random(m.nq(), n);
  P.colwise() += q0;
  const BSpline spline(degree, BSpline::clampedUniformKnots(degree, n, 0.0, 3.0), P);
  const double ta = spline.breakpoints()[2] + 0.01, tb = ta + 0.2;
  std::vector<LinkPoint> pts;
  for (const char* foot : {"RLEG_LINK5", "LLEG_LINK5"})
    for (double x : {-0.1, 0.13})
      for (double y : {-0.075, 0.056}) pts.push_back(m.linkPoint(foot, Eigen::Vector3d(x, y, -0.105)));
  DataJet<K> d(m);
  IntervalExpansion<K> out;
  for (auto _ : state) {
    expandOnInterval<K>(m, root, d, spline, ta, tb, pts, out);
    benchmark::DoNotOptimize(out.wrench.data());
  }
}
BENCHMARK(BM_Model_Hrp2ExpansionOrder5FromBSpline);
}  // namespace
