// Are the shipped motions physically usable by the force optimization? Checked densely on the
// fitted splines against the soles of data/robots/*/contacts.yaml (read here, independently of the
// generator's hard-coded sole centres) and the model's Newton-Euler wrench d_f (eq. (8)):
//   - the CoM's ground projection stays inside the support polygon (single support: the right
//     sole alone; double support: the convex hull of both soles);
//   - the centre of pressure of d_f, which does not depend on how the force is distributed, stays
//     inside the same polygon and the net normal force is positive. Outside, no contact forces
//     can exist and the force problem would be infeasible by construction.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/kinematics.hpp"
#include "robot_fixture.hpp"

using namespace contacto;
using contacto::motion_testing::robot;
using contacto::motion_testing::RobotSetup;
using contacto::motion_testing::shippedMotion;

namespace {

// Margin required between the CoM projection / CoP and the polygon's edges. Any positive margin
// makes the force problem feasible; 1 cm leaves room for the friction cones' tilt and is well
// below the margins the motions are designed for (docs/motion.md: ~30 mm at the sway crests,
// ~4 cm around the sole centre in single support).
constexpr double kPolygonMargin = 0.01;  // m

/// Corners (link frame, 3 x n) of the surface `surface` of a contacts.yaml file.
Eigen::Matrix3Xd soleCorners(const std::string& robot_name, const std::string& surface, std::string& link) {
  const YAML::Node root = YAML::LoadFile(contacto::testing::robotFile(robot_name, "contacts.yaml"));
  const YAML::Node s = root[surface];
  link = s["link"].as<std::string>();
  const YAML::Node c = s["corners"];
  Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(c.size()));
  for (std::size_t i = 0; i < c.size(); ++i)
    for (int a = 0; a < 3; ++a) p(a, static_cast<Eigen::Index>(i)) = c[i][a].as<double>();
  return p;
}

/// Counter-clockwise convex hull of 2D points (monotone chain).
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

/// Signed distance from x to the boundary of a CCW convex polygon (> 0 inside).
double insideDistance(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& x) {
  double d = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = (b - a).normalized();
    d = std::min(d, e.x() * (x - a).y() - e.y() * (x - a).x());
  }
  return d;
}

class SupportPolygonTest : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST(SupportPolygonGeometry, HullAndDistanceOnASquare) {
  const auto h = convexHull({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}});
  ASSERT_EQ(h.size(), 4u);
  EXPECT_NEAR(insideDistance(h, {0.5, 0.5}), 0.5, 1e-15);
  EXPECT_NEAR(insideDistance(h, {0.9, 0.5}), 0.1, 1e-15);
  EXPECT_NEAR(insideDistance(h, {1.2, 0.5}), -0.2, 1e-15);
}

TEST_P(SupportPolygonTest, ComProjectionAndCentreOfPressureStayInsideTheSupportPolygon) {
  const std::string name = GetParam();
  const std::string robot_name = name.substr(0, name.find('_'));
  const GeneratedMotion& g = shippedMotion(name);
  const RobotSetup& r = robot(robot_name);
  const Model& m = r.model;
  const bool single = g.spec.kind == MotionKind::SingleSupportLowerCom;

  std::string right_link, left_link;
  const Eigen::Matrix3Xd right = soleCorners(robot_name, "RightFoot", right_link);
  const Eigen::Matrix3Xd left = soleCorners(robot_name, "LeftFoot", left_link);
  ASSERT_EQ(right_link, g.motion.root_link);  // the motion stands on the right sole

  const FixedRoot root = g.motion.fixedRoot(m);
  Data<double> d(m);
  const double T = g.motion.duration();
  const int n = static_cast<int>(std::ceil(T * 1250.0));  // 1.25 kHz, off the generator's grid
  double com_margin = INFINITY, cop_margin = INFINITY, min_fz = INFINITY, flatness = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = T * i / n;
    forwardKinematics(m, root, d, g.motion.position(t), g.motion.velocity(t), g.motion.acceleration(t));
    // Support polygon and ground height from the soles in contact at this instant.
    const Eigen::Isometry3d Tr = toIsometry(framePose(m, d, m.linkIndex(right_link)));
    Eigen::Matrix3Xd corners = Tr * right;
    if (!single) {
      const Eigen::Isometry3d Tl = toIsometry(framePose(m, d, m.linkIndex(left_link)));
      Eigen::Matrix3Xd both(3, right.cols() + left.cols());
      both << corners, Tl * left;
      corners = both;
    }
    const double z = corners.row(2).mean();
    flatness = std::max(flatness, (corners.row(2).array() - z).abs().maxCoeff());
    std::vector<Eigen::Vector2d> pts;
    for (Eigen::Index c = 0; c < corners.cols(); ++c) pts.emplace_back(corners(0, c), corners(1, c));
    const std::vector<Eigen::Vector2d> polygon = convexHull(pts);

    com_margin = std::min(com_margin, insideDistance(polygon, centerOfMass(m, d).head<2>()));
    // d_f = [F; M_O] is the total force / moment about O the environment must apply. On a plane
    // z = const with free moment only about the normal: M_O = p x F + tau e_z, hence
    // p_x = (z F_x - M_y) / F_z, p_y = (z F_y + M_x) / F_z.
    const Vector6<double> w = newtonEulerWrench(m, d);
    const double Fz = w[2];
    min_fz = std::min(min_fz, Fz);
    const Eigen::Vector2d cop((z * w[0] - w[4]) / Fz, (z * w[1] + w[3]) / Fz);
    cop_margin = std::min(cop_margin, insideDistance(polygon, cop));
  }
  // HRP-2's half-sitting puts both soles flat on z = 0. JVRC-1's (mc_rtc stance, base at identity)
  // does not: the right sole is tilted by 0.021 rad, the left by 0.0099 rad, so the corners spread
  // over 1.8 mm in height. The CoP is then taken on their mean plane; a 2 mm height error moves it
  // by 2 mm * |F_t| / F_z, far below the margin.
  EXPECT_LE(flatness, robot_name == "hrp2" ? 1e-6 : 2.5e-3) << "sole corners off one horizontal plane";
  EXPECT_GT(min_fz, 0.5 * m.weight()) << "net normal force";
  EXPECT_GE(com_margin, kPolygonMargin) << "CoM projection to the polygon edge";
  EXPECT_GE(cop_margin, kPolygonMargin) << "centre of pressure to the polygon edge";
  RecordProperty("com_margin_mm", std::to_string(1e3 * com_margin));
  RecordProperty("cop_margin_mm", std::to_string(1e3 * cop_margin));
}

INSTANTIATE_TEST_SUITE_P(Shipped, SupportPolygonTest, ::testing::ValuesIn(shippedMotionNames()),
                         [](const auto& info) { return info.param; });
