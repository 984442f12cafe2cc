// Robot geometry from small URDFs written here: primitive visuals read as written, solids between
// joint origins whose radius gives the link's mass (closed-form volumes), sensors (massless
// leaves) skipped, meshes listed, feet resting on their soles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contacto/core/error.hpp"
#include "contacto/model/model.hpp"
#include "contacto/viewer/robot_geometry.hpp"
#include "testing/data.hpp"

namespace {

namespace ct = contacto::testing;

using namespace contacto;
using namespace contacto::viewer;

// base (2 kg, two children 0.3 m and 0.4 m away) -> arm (1 kg, leaf, CoM 0.1 m along x)
//                                                -> box_link (box + cylinder + sphere visuals)
//                                                -> sensor (massless leaf, fixed)
//                                                -> meshy (mesh visual only, 0.5 kg leaf, CoM at origin)
const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="toy">
  <material name="red"><color rgba="0.8 0.1 0.1 1"/></material>
  <link name="base"><inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="box_link">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><origin xyz="0 0 0.05" rpy="0 0 1.5707963267948966"/><geometry><box size="0.1 0.2 0.3"/></geometry><material name="red"/></visual>
    <visual><geometry><cylinder radius="0.04" length="0.25"/></geometry></visual>
    <visual><geometry><sphere radius="0.07"/></geometry></visual>
  </link>
  <link name="sensor"/>
  <link name="meshy">
    <inertial><mass value="0.5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><mesh filename="package://toy/meshes/hand.stl"/></geometry></visual>
  </link>
  <joint name="j_arm" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j_box" type="revolute"><parent link="base"/><child link="box_link"/><origin xyz="0 0.4 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j_sensor" type="fixed"><parent link="base"/><child link="sensor"/><origin xyz="0.2 0 0"/></joint>
  <joint name="j_meshy" type="fixed"><parent link="arm"/><child link="meshy"/><origin xyz="0 0 0"/></joint>
</robot>)";

TEST(RobotGeometry, SolidRadiusMatchesClosedFormVolumes) {
  const double m = 2.0, V = m / kDensity, pi = std::numbers::pi;
  // A sphere.
  EXPECT_NEAR(solidRadius(m, {Eigen::Vector3d(1, 2, 3)}), std::cbrt(3 * V / (4 * pi)), 1e-12);
  // A capsule of length L: pi r^2 L + 4/3 pi r^3 = V.
  const double L = 0.4;
  const double rc = solidRadius(m, {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, L, 0)});
  EXPECT_NEAR(pi * rc * rc * L + 4.0 / 3.0 * pi * rc * rc * rc, V, 1e-12 * V);
  // A square slab a x a (tilted, with an interior point): 2 r a^2 + 2 pi r^2 a + 4/3 pi r^3 = V.
  const double a = 0.2;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> square = {R * Eigen::Vector3d(0, 0, 0), R * Eigen::Vector3d(a, 0, 0), R * Eigen::Vector3d(a, a, 0),
                                         R * Eigen::Vector3d(0, a, 0), R * Eigen::Vector3d(0.05, 0.1, 0)};
  const double rs = solidRadius(m, square);
  EXPECT_NEAR(2 * rs * a * a + 2 * pi * rs * rs * a + 4.0 / 3.0 * pi * rs * rs * rs, V, 1e-12 * V);
  EXPECT_EQ(solidRadius(0.0, square), 0.0);
}

TEST(RobotGeometry, PrimitivesSolidsSensorsAndMeshes) {
  const Model model = Model::fromUrdfString(kUrdf, "toy.urdf");
  const RobotGeometry g = buildRobotGeometry(model, kUrdf, "toy.urdf");
  const std::size_t base = model.linkIndex("base"), arm = model.linkIndex("arm"), box = model.linkIndex("box_link");
  const std::size_t meshy = model.linkIndex("meshy");

  ASSERT_EQ(g.visuals.size(), 3u);
  ASSERT_EQ(g.visual_links, std::vector<std::size_t>{box});
  EXPECT_EQ(g.visuals[0].kind, ShapeKind::Box);
  EXPECT_TRUE(g.visuals[0].size.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(g.visuals[0].origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.05)));
  // rpy yaw of 90 degrees: the shape's x axis is the link's y axis.
  EXPECT_LT((g.visuals[0].origin.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  ASSERT_TRUE(g.visuals[0].rgba.has_value());
  EXPECT_NEAR((*g.visuals[0].rgba)[0], 0.8, 1e-6);  // urdfdom keeps colours as float
  EXPECT_EQ(g.visuals[1].kind, ShapeKind::Cylinder);
  EXPECT_DOUBLE_EQ(g.visuals[1].size[0], 0.04);
  EXPECT_DOUBLE_EQ(g.visuals[1].size[1], 0.25);
  EXPECT_FALSE(g.visuals[1].rgba.has_value());
  EXPECT_EQ(g.visuals[2].kind, ShapeKind::Sphere);
  EXPECT_DOUBLE_EQ(g.visuals[2].size[0], 0.07);
  EXPECT_EQ(g.mesh_links, std::vector<std::string>{"meshy"});

  // base: one rounded hull over its origin, arm's and box_link's origins (not the massless sensor),
  // weighing its 2 kg. arm: nothing (its only child, meshy, sits at its origin: a zero-length
  // chain). box_link: its visuals. meshy (a leaf, CoM at its origin): a sphere of 0.5 kg.
  ASSERT_EQ(g.solids.size(), 2u);
  const Solid& hull = g.solids[0];
  EXPECT_EQ(hull.owner_link, base);
  ASSERT_EQ(hull.anchors.size(), 3u);
  std::vector<std::size_t> links;
  for (std::size_t a : hull.anchors) {
    EXPECT_TRUE(g.anchors[a].in_link.isZero());
    links.push_back(g.anchors[a].link);
  }
  EXPECT_EQ(links, (std::vector<std::size_t>{base, arm, box}));
  EXPECT_NEAR(hull.radius, solidRadius(2.0, {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0, 0.4, 0)}),
              1e-15);
  const Solid& sphere = g.solids[1];
  EXPECT_EQ(sphere.owner_link, meshy);
  ASSERT_EQ(sphere.anchors.size(), 1u);
  EXPECT_NEAR(sphere.radius, std::cbrt(3 * 0.5 / (4 * std::numbers::pi * kDensity)), 1e-12);
}

TEST(RobotGeometry, FootSlabRestsOnTheSole) {
  const Model model = Model::fromUrdfString(kUrdf, "toy.urdf");
  // A sole under `meshy`, 0.1 m below its origin, normal into the foot = +z.
  SoleOutline sole{model.linkIndex("meshy"), Eigen::Matrix3Xd(3, 4), Eigen::Vector3d::UnitZ()};
  sole.corners << -0.1, 0.1, 0.1, -0.1, -0.05, -0.05, 0.05, 0.05, -0.1, -0.1, -0.1, -0.1;
  const RobotGeometry g = buildRobotGeometry(model, kUrdf, "toy.urdf", {sole});
  int slabs = 0, posts = 0;
  for (const Solid& s : g.solids) {
    if (s.owner_link != sole.link) continue;
    if (s.anchors.size() == 4) {
      ++slabs;
      // Raised by its radius: its lowest point touches the sole plane z = -0.1.
      for (std::size_t a : s.anchors) EXPECT_NEAR(g.anchors[a].in_link.z() - s.radius, -0.1, 1e-15);
      std::vector<Eigen::Vector3d> corners;
      for (Eigen::Index k = 0; k < 4; ++k) corners.push_back(sole.corners.col(k));
      EXPECT_NEAR(s.radius, std::max(kMinRadius, solidRadius(0.5, corners)), 1e-15);
    } else if (s.anchors.size() == 2) {
      ++posts;  // from the link origin down to the slab
      EXPECT_TRUE(g.anchors[s.anchors[0]].in_link.isZero());
      EXPECT_NEAR(g.anchors[s.anchors[1]].in_link.z(), -0.1 + s.radius, 1e-15);
    }
  }
  EXPECT_EQ(slabs, 1);
  EXPECT_EQ(posts, 1);
}

TEST(RobotGeometry, ShippedModelsGetSolidsOnEveryLimb) {
  for (const char* robot : {"hrp2", "jvrc1"}) {
    const std::string path = ct::robotFile(robot, std::string(robot) + ".urdf");
    const Model model = Model::fromUrdfFile(path);
    const RobotGeometry g = buildRobotGeometryFromFile(model, path);
    EXPECT_TRUE(g.visuals.empty()) << robot << ": the shipped models have no visuals";
    // Every moving joint with a non-zero offset has its child link's origin as a capsule end.
    std::vector<bool> reached(model.nlinks(), false);
    for (const Solid& s : g.solids) {
      for (std::size_t a : s.anchors) reached[g.anchors[a].link] = true;
      EXPECT_GE(s.radius, kMinRadius);
      EXPECT_LE(s.radius, kMaxRadius);
    }
    for (const JointInfo& j : model.joints()) {
      if (j.type != JointType::Fixed && j.origin.translation().norm() > 1e-3) {
        EXPECT_TRUE(reached[model.linkIndex(j.child_link)]) << robot << ": joint " << j.name;
      }
    }
  }
}

TEST(RobotGeometry, NegativeSizeIsAnError) {
  std::string bad = kUrdf;
  bad.replace(bad.find("radius=\"0.07\""), 13, "radius=\"-1\"");
  const Model model = Model::fromUrdfString(kUrdf, "toy.urdf");
  try {
    buildRobotGeometry(model, bad, "bad.urdf");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.urdf: link 'box_link': visual sphere radius"), std::string::npos) << e.what();
  }
}

}  // namespace
