// Output helpers: uniform output times, CSV column layout (checked against the URDF text itself),
// B-spline JSON round trip, check-table formatting inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "contacto/core/error.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "contacto/model/model.hpp"
#include "io_test_paths.hpp"

namespace {

using contacto::io::outputTimes;

TEST(Outputs, TimesAreUniformAndIncludeBothEnds) {
  const auto t = outputTimes(0.0, 2.2, 1000.0);
  ASSERT_EQ(t.size(), 2201u);  // 2.2 * 1000 = 2199.9999999999995 in doubles: still 2200 steps
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 2.2);
  for (std::size_t i = 0; i < t.size(); ++i) ASSERT_NEAR(t[i], 1e-3 * static_cast<double>(i), 1e-15);
  // A duration that is not a whole number of steps: the last step is shorter.
  const auto u = outputTimes(0.0, 1.0005, 1000.0);
  ASSERT_EQ(u.size(), 1002u);
  EXPECT_DOUBLE_EQ(u[1000], 1.0);
  EXPECT_EQ(u.back(), 1.0005);
  const auto v = outputTimes(0.5, 1.5, 4.0);
  EXPECT_EQ(v, (std::vector<double>{0.5, 0.75, 1.0, 1.25, 1.5}));
  EXPECT_THROW(outputTimes(0.0, 1.0, 0.0), contacto::NumericError);
  EXPECT_THROW(outputTimes(1.0, 1.0, 10.0), contacto::NumericError);
}

/// Non-fixed joint names of a URDF, read from its text with a regex (not through the model layer).
std::vector<std::string> movingJointsOf(const std::string& urdf_path) {
  const std::string text = contacto::testing::readText(urdf_path);
  const std::regex joint(R"re(<joint\s+name="([^"]+)"\s+type="([^"]+)")re");
  std::vector<std::string> names;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), joint); it != std::sregex_iterator(); ++it)
    if ((*it)[2] != "fixed") names.push_back((*it)[1]);
  return names;
}

TEST(Outputs, TrajectoryColumnsAreEveryNonFixedUrdfJointInOrder) {
  for (const char* robot : {"hrp2", "jvrc1"}) {
    SCOPED_TRACE(robot);
    const std::string urdf = contacto::testing::robotFile(robot, std::string(robot) + ".urdf");
    const auto expected_joints = movingJointsOf(urdf);
    ASSERT_FALSE(expected_joints.empty());
    const auto columns = contacto::io::trajectoryColumns(contacto::Model::fromUrdfFile(urdf));
    ASSERT_EQ(columns.size(), 8 + expected_joints.size());
    EXPECT_EQ(std::vector<std::string>(columns.begin(), columns.begin() + 8),
              (std::vector<std::string>{"t", "base.x", "base.y", "base.z", "base.qw", "base.qx", "base.qy", "base.qz"}));
    EXPECT_EQ(std::vector<std::string>(columns.begin() + 8, columns.end()), expected_joints);
  }
  // JVRC-1: 44 revolute joints including 10 finger mimic joints (data/robots/README.md).
  EXPECT_EQ(movingJointsOf(contacto::testing::robotFile("jvrc1", "jvrc1.urdf")).size(), 44u);
}

TEST(Outputs, ForceColumnsFollowThePointOrder) {
  const auto c = contacto::io::forceColumns({{"RightFoot", 0}, {"RightFoot", 1}, {"LeftFoot", 0}});
  ASSERT_EQ(c.size(), 1u + 27u);
  EXPECT_EQ(c[0], "t");
  EXPECT_EQ(c[1], "RightFoot.0.px");
  EXPECT_EQ(c[9], "RightFoot.0.nz");
  EXPECT_EQ(c[10], "RightFoot.1.px");
  EXPECT_EQ(c[19], "LeftFoot.0.px");
  EXPECT_EQ(c[24], "LeftFoot.0.fz");
  const auto s = contacto::io::surfaceForceColumns({{"A", 3}});
  EXPECT_EQ(s, (std::vector<std::string>{"t", "A.3.ft1", "A.3.ft2", "A.3.fn"}));
}

TEST(Outputs, SplineJsonRoundTripIsExact) {
  const int degree = 3, n = 9;
  Eigen::MatrixXd P(4, n);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 4; ++r) P(r, i) = std::sin(0.7 * i + r) / 3.0;
  const contacto::BSpline b(degree, contacto::BSpline::clampedUniformKnots(degree, n, 0.0, 2.2), P);
  const nlohmann::json j = contacto::io::splineToJson(b);
  const contacto::BSpline back = contacto::io::splineFromJson(nlohmann::json::parse(j.dump()), "test");
  EXPECT_EQ(back.degree(), degree);
  EXPECT_EQ(back.knots(), b.knots());
  EXPECT_EQ(back.controlPoints(), b.controlPoints());  // bit for bit through the text
  for (double t : {0.0, 0.31, 1.1, 2.2}) EXPECT_EQ(back.evaluate(t), b.evaluate(t));
  nlohmann::json broken = j;
  broken["control_points"][2] = {1.0, 2.0};
  EXPECT_THROW(contacto::io::splineFromJson(broken, "test"), contacto::InputError);
  broken = j;
  broken.erase("knots");
  EXPECT_THROW(contacto::io::splineFromJson(broken, "test"), contacto::InputError);
}

TEST(Outputs, DenseCheckLimits) {
  contacto::DenseCheck dc;
  dc.max_fed_residual = 1e-10;
  dc.min_normal_force = 1.0;
  dc.min_cone_margin = 0.5;
  dc.max_cone_ratio = 0.9;
  EXPECT_TRUE(contacto::io::denseCheckPasses(dc, 500.0));
  dc.max_fed_residual = 1e-6;  // > 1e-9 * 500 N
  EXPECT_FALSE(contacto::io::denseCheckPasses(dc, 500.0));
  dc.max_fed_residual = 0.0;
  dc.min_cone_margin = -2e-6;
  EXPECT_FALSE(contacto::io::denseCheckPasses(dc, 500.0));
  dc.min_cone_margin = -5e-7;
  EXPECT_TRUE(contacto::io::denseCheckPasses(dc, 500.0));
  dc.min_normal_force = -1e-3;
  EXPECT_FALSE(contacto::io::denseCheckPasses(dc, 500.0));
}

}  // namespace
