// Motion layer: time to generate each shipped motion (keyframe IK + B-spline fit + dense check),
// one whole-body IK solve, and loading a shipped CSV.
#include <string>

#include <benchmark/benchmark.h>

#include "contacto/model/posture.hpp"
#include "contacto/motion/motion_csv.hpp"
#include "contacto/motion/shipped_motions.hpp"
#include "contacto/motion/whole_body_ik.hpp"
#include "contacto/model/kinematics.hpp"

namespace {

using namespace contacto;

std::string robotDir(const std::string& robot) { return std::string(CONTACTO_SOURCE_DATA_DIR) + "/robots/" + robot; }

const Model& model(const std::string& robot) {
  static const Model hrp2 = Model::fromUrdfFile(robotDir("hrp2") + "/hrp2.urdf");
  static const Model jvrc1 = Model::fromUrdfFile(robotDir("jvrc1") + "/jvrc1.urdf");
  return robot == "hrp2" ? hrp2 : jvrc1;
}

void BM_GenerateMotion(benchmark::State& state, const std::string& name) {
  const std::string robot = name.substr(0, name.find('_'));
  const Model& m = model(robot);
  const MotionSpec spec = shippedMotionSpec(m, name, robotDir(robot));
  for (auto _ : state) {
    GeneratedMotion g = generateMotion(m, spec);
    benchmark::DoNotOptimize(g.check.max_position_drift);
  }
}

// One IK solve from half-sitting: CoM 4 cm sideways and 6 cm down, left sole held, posture.
void BM_WholeBodyIkSolve(benchmark::State& state, const std::string& robot) {
  const Model& m = model(robot);
  const ShippedRobot info = shippedRobot(robot);
  const Eigen::VectorXd q0 = loadPosture(m, robotDir(robot) + "/halfsitting.yaml");
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = info.base_height;
  const FixedRoot root(m, info.right_sole, linkPoseFromUrdfRoot(m, info.right_sole, q0, base));
  Data<double> d(m);
  forwardKinematics(m, root, d, q0);
  const Pose<double> left = framePose(m, d, m.linkIndex(info.left_sole));
  const std::vector<IkTask> tasks{IkTask::pose(m, info.left_sole, left.rotation, left.translation),
                                  IkTask::centerOfMass(centerOfMass(m, d) + Eigen::Vector3d(0, -0.04, -0.06)),
                                  IkTask::posture(q0)};
  WholeBodyIk ik(m, root);
  int iterations = 0;
  for (auto _ : state) {
    IkResult r = ik.solve(tasks, q0);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.q.data());
  }
  state.counters["iterations"] = iterations;
}

void BM_LoadMotionCsv(benchmark::State& state) {
  const Model& m = model("hrp2");
  MotionCsvLoadOptions o;
  o.root_link = "RLEG_LINK5";
  o.spline.control_points = 16;
  const std::string path = std::string(CONTACTO_SOURCE_DATA_DIR) + "/motions/hrp2_lower_com.csv";
  for (auto _ : state) {
    JointMotion j = loadMotionCsv(m, path, o);
    benchmark::DoNotOptimize(j.trajectory.controlPoints().data());
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_GenerateMotion, hrp2_lower_com, std::string("hrp2_lower_com"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateMotion, hrp2_single_support_lower_com, std::string("hrp2_single_support_lower_com"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateMotion, hrp2_sway_com, std::string("hrp2_sway_com"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateMotion, jvrc1_lower_com, std::string("jvrc1_lower_com"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateMotion, jvrc1_single_support_lower_com, std::string("jvrc1_single_support_lower_com"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateMotion, jvrc1_sway_com, std::string("jvrc1_sway_com"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WholeBodyIkSolve, hrp2, std::string("hrp2"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WholeBodyIkSolve, jvrc1, std::string("jvrc1"))->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LoadMotionCsv)->Unit(benchmark::kMillisecond);
