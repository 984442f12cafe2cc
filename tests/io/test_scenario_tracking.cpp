// motion.optimized's tracking fields (io/scenario_tracking.hpp, docs/scenarios.md): parsed values,
// clear errors for bad fields (file and field named), a generated reference motion built as
// motion.generated would build it and brought to normalized time, pose-goal targets from offsets.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "contacto/core/error.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/scenario_tracking.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "io_test_paths.hpp"

namespace {

namespace fs = std::filesystem;
using namespace contacto;
using contacto::testing::examplesDir;
using contacto::testing::readText;

std::string example() { return readText(examplesDir() / "hrp2_squat_reach_trajopt.yaml"); }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << "test setup: '" << from << "' not found";
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

io::Scenario parse(const std::string& text) {
  return io::parseScenario(text, (examplesDir() / "bad.yaml").string(), examplesDir());
}

void expectError(const std::string& text, const std::vector<std::string>& fragments) {
  try {
    parse(text);
    ADD_FAILURE() << "expected an InputError for " << fragments.front();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

const char* kGoal =
    "{link: LARM_LINK6, point: [0.0, 0.0, -0.1], time: 2.2, offset: [0.10, 0.0, 0.05], position_tolerance: 2.0e-3}";

}  // namespace

TEST(ScenarioTracking, ValuesOfTheShippedExample) {
  const io::Scenario s = parse(example());
  const io::OptimizedMotionParams& p = s.motion.optimized;
  EXPECT_EQ(p.reference, "posture");
  EXPECT_DOUBLE_EQ(p.weight_reference, 0.01);
  ASSERT_EQ(p.pose_goals.size(), 1u);
  EXPECT_EQ(p.pose_goals[0].link, "LARM_LINK6");
  EXPECT_EQ(p.pose_goals[0].point, Eigen::Vector3d(0, 0, -0.1));
  EXPECT_DOUBLE_EQ(p.pose_goals[0].time, 2.2);
  EXPECT_FALSE(p.pose_goals[0].position);
  EXPECT_EQ(*p.pose_goals[0].offset, Eigen::Vector3d(0.10, 0.0, 0.05));
  EXPECT_FALSE(p.pose_goals[0].orientation);
  EXPECT_DOUBLE_EQ(p.pose_goals[0].position_tolerance, 2e-3);
  EXPECT_DOUBLE_EQ(p.pose_goals[0].orientation_tolerance, 1e-2);  // the default
}

TEST(ScenarioTracking, BadFieldsAreNamed) {
  const std::string text = example();
  const std::string goal = kGoal;
  expectError(replaced(text, "    reference: posture\n", ""),
              {"motion.optimized.weights.reference", "needs motion.optimized.reference"});
  expectError(replaced(text, "reference: 0.01", "reference: 0.0"),
              {"motion.optimized.reference", "needs motion.optimized.weights.reference > 0"});
  expectError(replaced(text, "reference: 0.01", "reference: -1"), {"motion.optimized.weights.reference", ">= 0"});
  expectError(replaced(text, "reference: posture", "reference: keyframes"), {"motion.optimized.reference"});
  expectError(replaced(text, "reference: posture", "reference: {optimized: {duration: 2.2}}"),
              {"motion.optimized.reference", "not optimized"});
  expectError(replaced(text, goal, replaced(goal, "time: 2.2", "time: 3.0")), {"motion.optimized.goals.poses[0].time"});
  expectError(replaced(text, goal, replaced(goal, "offset:", "position: [0, 0, 1], offset:")),
              {"motion.optimized.goals.poses[0]", "exactly one of position"});
  expectError(replaced(text, goal, replaced(goal, "offset: [0.10, 0.0, 0.05], ", "")),
              {"motion.optimized.goals.poses[0]", "exactly one of position"});
  expectError(replaced(text, goal, replaced(goal, "link: LARM_LINK6, ", "")),
              {"motion.optimized.goals.poses[0].link", "required"});
  expectError(replaced(text, goal, replaced(goal, "position_tolerance: 2.0e-3", "orientation: [1, 1, 0, 0]")),
              {"motion.optimized.goals.poses[0].orientation", "unit quaternion"});
  expectError(replaced(text, goal, replaced(goal, "position_tolerance", "tolerance")),
              {"motion.optimized.goals.poses[0]", "tolerance"});
  expectError(replaced(text, "      poses:\n        - " + goal, "      poses: []"), {"motion.optimized.goals.poses"});
}

TEST(ScenarioTracking, UnknownLinkIsNamedWhenTheModelIsKnown) {
  const io::Scenario s = parse(replaced(example(), "LARM_LINK6", "LARM_LINK9"));
  const io::ScenarioSetup setup = io::buildScenarioSetup(s);
  const FixedRoot root(*setup.model, "RLEG_LINK5", Eigen::Isometry3d::Identity());
  try {
    io::trackingSettings(s, *setup.model, root, setup.reference_posture);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("motion.optimized.goals.poses[0].link: no link 'LARM_LINK9'"), std::string::npos)
        << e.what();
  }
}

TEST(ScenarioTracking, TargetsAndAGeneratedReferenceInNormalizedTime) {
  // The reference: the shipped sway's generated motion with this squat's duration.
  std::string text = replaced(example(), "reference: posture",
                              "reference: {generated: {kind: sway_com, duration: 2.2, com_offset: 0.02, "
                              "sway_ramp: 0.5, control_points: 25}}");
  const io::Scenario s = parse(text);
  ASSERT_EQ(s.motion.optimized.reference, "motion");
  const io::ScenarioSetup setup = io::buildScenarioSetup(s);
  const Model& model = *setup.model;
  const Eigen::Isometry3d rootPose =
      linkPoseFromUrdfRoot(model, setup.contacts.root().link, setup.reference_posture, s.robot.base_pose);
  const FixedRoot root(model, setup.contacts.root().link, rootPose);
  const TrackingSettings t = io::trackingSettings(s, model, root, setup.reference_posture);
  ASSERT_TRUE(t.reference);
  EXPECT_DOUBLE_EQ(t.reference->t0(), 0.0);
  EXPECT_DOUBLE_EQ(t.reference->t1(), 1.0);
  // The same motion as motion.generated gives, at t = s T.
  io::Scenario given = s;
  given.motion = *s.motion.optimized.reference_motion;
  const io::ScenarioProblem pb = io::buildScenarioProblem(given);
  double worst = 0.0;
  for (int i = 0; i <= 100; ++i) {
    const double u = i / 100.0;
    worst = std::max(worst, (t.reference->evaluate(u) - pb.input.motion.evaluate(pb.input.motion.t0() + u * 2.2))
                                .cwiseAbs()
                                .maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
  // The pose goal's target: the point's position in the posture plus the offset.
  ASSERT_EQ(t.poses.size(), 1u);
  Data<double> d(model);
  forwardKinematics(model, root, d, setup.reference_posture);
  const Eigen::Vector3d start = pointPosition(model, d, model.linkPoint("LARM_LINK6", Eigen::Vector3d(0, 0, -0.1)));
  EXPECT_LT((t.poses[0].position - start - Eigen::Vector3d(0.10, 0.0, 0.05)).norm(), 1e-14);
  EXPECT_DOUBLE_EQ(t.poses[0].s, 1.0);
  // A reference of another duration is refused.
  const io::Scenario longer = parse(replaced(text, "duration: 2.2, com_offset", "duration: 3.0, com_offset"));
  try {
    io::trackingSettings(longer, model, root, setup.reference_posture);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("motion.optimized.reference: the reference lasts 3"), std::string::npos) << e.what();
  }
}
