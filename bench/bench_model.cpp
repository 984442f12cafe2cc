// Model layer benchmarks (HRP-2): d_f at one instant in double; see docs/benchmarks.md "## model".
#include <benchmark/benchmark.h>

#include <string>

#include "contacto/model/dynamics.hpp"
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
}  // namespace
