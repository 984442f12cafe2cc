// Point masses and degenerate (positive semi-definite) inertias, as vendors' URDFs have them on
// camera and sensor frames: accepted on fixed and on moving joints, and the model's mass, centre of
// mass and Newton-Euler wrench d_f equal a hand computation (point masses on known circles).
// Indefinite inertias, inertias no rigid body has (triangle inequality), negative masses and
// absurd numbers stay refused, with the link named.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"

namespace {

using contacto::InputError;
using contacto::Model;

std::string inertial(const std::string& mass, const std::string& xyz, const std::string& ixx, const std::string& iyy,
                     const std::string& izz) {
  return "<inertial><origin xyz=\"" + xyz + "\" rpy=\"0 0 0\"/><mass value=\"" + mass + "\"/><inertia ixx=\"" + ixx +
         "\" ixy=\"0\" ixz=\"0\" iyy=\"" + iyy + "\" iyz=\"0\" izz=\"" + izz + "\"/></inertial>";
}

/// base (10 kg) -- fixed --> camera (10 g point mass, CoM 1 cm ahead of its frame)
///              -- fixed --> sensor (0.3 kg thin rod along z: inertia diag(0.1, 0.1, 0))
///              -- j1 (revolute z at (0, 0, 0.3)) --> arm (2 kg, CoM 0.3 m along x)
///                   -- j2 (revolute y at (0.6, 0, 0)) --> tool (0.5 kg point mass at the joint)
std::string robot(const std::string& tool_inertial) {
  return std::string("<robot name=\"points\">") + "<link name=\"base\">" +
         inertial("10", "0 0 0.1", "1", "1", "1") + "</link>" + "<link name=\"camera\">" +
         inertial("0.01", "0.01 0 0", "0", "0", "0") + "</link>" + "<link name=\"sensor\">" +
         inertial("0.3", "0 0 0", "0.1", "0.1", "0") + "</link>" + "<link name=\"arm\">" +
         inertial("2", "0.3 0 0", "0.02", "0.02", "0.01") + "</link>" + "<link name=\"tool\">" + tool_inertial +
         "</link>" +
         "<joint name=\"camera_joint\" type=\"fixed\"><parent link=\"base\"/><child link=\"camera\"/>"
         "<origin xyz=\"0.2 0 0.5\" rpy=\"0 0 0\"/></joint>"
         "<joint name=\"sensor_joint\" type=\"fixed\"><parent link=\"base\"/><child link=\"sensor\"/>"
         "<origin xyz=\"0 0.1 0.2\" rpy=\"0 0 0\"/></joint>"
         "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>"
         "<origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>"
         "<limit lower=\"-3\" upper=\"3\" velocity=\"10\" effort=\"10\"/></joint>"
         "<joint name=\"j2\" type=\"revolute\"><parent link=\"arm\"/><child link=\"tool\"/>"
         "<origin xyz=\"0.6 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 1 0\"/>"
         "<limit lower=\"-3\" upper=\"3\" velocity=\"10\" effort=\"10\"/></joint></robot>";
}

std::string pointTool() { return inertial("0.5", "0 0 0", "0", "0", "0"); }

std::string errorOf(const std::string& urdf) {
  try {
    Model::fromUrdfString(urdf, "test.urdf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(PointMasses, AcceptedOnFixedAndMovingJointsWithHandComputedMassCoMAndWrench) {
  const Model m = Model::fromUrdfString(robot(pointTool()), "test.urdf");
  EXPECT_DOUBLE_EQ(m.totalMass(), 10 + 0.01 + 0.3 + 2 + 0.5);
  EXPECT_EQ(m.nbodies(), 3u);  // base (+ camera, sensor merged), arm, tool

  // The base fixed in the world at the origin; j1 turns at a constant rate w, j2 stands still.
  const contacto::FixedRoot root(m, "base", Eigen::Isometry3d::Identity());
  contacto::Data<double> data(m);
  const double q1 = 0.7, q2 = -0.4, w = 1.3;
  Eigen::VectorXd q(2), qd(2), qdd(2);
  q << q1, q2;
  qd << w, 0.0;
  qdd << 0.0, 0.0;
  const Eigen::Matrix<double, 6, 1> df = contacto::newtonEulerWrench(m, root, data, q, qd, qdd);

  // Hand computation: point positions and accelerations of every mass.
  const Eigen::Vector3d g(0, 0, -9.81);
  const Eigen::Vector3d u(std::cos(q1), std::sin(q1), 0);  // the arm's x axis in the world
  struct Mass {
    double m;
    Eigen::Vector3d c, a;  // position and acceleration of its centre
  };
  const Mass masses[] = {
      {10, {0, 0, 0.1}, Eigen::Vector3d::Zero()},
      {0.01, {0.21, 0, 0.5}, Eigen::Vector3d::Zero()},
      {0.3, {0, 0.1, 0.2}, Eigen::Vector3d::Zero()},
      {2, Eigen::Vector3d(0, 0, 0.3) + 0.3 * u, -w * w * 0.3 * u},  // on a circle of radius 0.3
      {0.5, Eigen::Vector3d(0, 0, 0.3) + 0.6 * u, -w * w * 0.6 * u},
  };
  double M = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero(), F = Eigen::Vector3d::Zero(), Mo = Eigen::Vector3d::Zero();
  for (const Mass& p : masses) {
    M += p.m;
    first += p.m * p.c;
    F += p.m * (p.a - g);
    Mo += p.m * p.c.cross(p.a - g);
  }
  // The arm spins about its own z axis at a constant rate: I w' = 0 and w x (I w) = 0 (w is an
  // eigenvector of its inertia); the rod and the base do not turn; the point masses have none.
  const Eigen::Vector3d com = contacto::centerOfMass(m, data);
  EXPECT_LT((com - first / M).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((df.head<3>() - F).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((df.tail<3>() - Mo).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PointMasses, AZeroMassZeroInertiaLinkIsAFrameOnly) {
  const Model m = Model::fromUrdfString(robot(inertial("0", "0 0 0", "0", "0", "0")), "test.urdf");
  EXPECT_DOUBLE_EQ(m.totalMass(), 10 + 0.01 + 0.3 + 2);
}

TEST(PointMasses, IndefiniteImpossibleNegativeAndAbsurdInertialsAreRefused) {
  EXPECT_NE(errorOf(robot(inertial("0.5", "0 0 0", "1", "1", "-0.5"))).find("link 'tool': <inertial>: inertia is not positive semi-definite"),
            std::string::npos);
  // diag(0.1, 0.1, 0.5): I_xx + I_yy < I_zz, no distribution of mass has it.
  EXPECT_NE(errorOf(robot(inertial("0.5", "0 0 0", "0.1", "0.1", "0.5"))).find("violate the triangle inequality"),
            std::string::npos);
  EXPECT_NE(errorOf(robot(inertial("-0.5", "0 0 0", "0", "0", "0"))).find("negative mass"), std::string::npos);
  EXPECT_NE(errorOf(robot(inertial("0.5", "0 0 0", "nan", "0", "0"))).find("link 'tool'"), std::string::npos);
  EXPECT_NE(errorOf(robot(inertial("0.5", "1e308 0 0", "0", "0", "0"))).find("<origin xyz> farther than"),
            std::string::npos);
  EXPECT_NE(errorOf(robot(inertial("1e300", "0 0 0", "0", "0", "0"))).find("mass 1e+300 kg"), std::string::npos);
}

TEST(UrdfBounds, LongChainsAreWalkedWithoutRecursionAndDeepNestingIsRefused) {
  // 20,000 links in a chain (a recursive walk overflowed the stack): built, with every link's mass.
  const int n = 20000;
  std::string chain = "<robot name=\"chain\">";
  for (int i = 0; i <= n; ++i)
    chain += "<link name=\"l" + std::to_string(i) + "\">" + inertial("0.001", "0 0 0", "1e-6", "1e-6", "1e-6") + "</link>";
  for (int i = 0; i < n; ++i)
    chain += "<joint name=\"j" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"l" + std::to_string(i) +
             "\"/><child link=\"l" + std::to_string(i + 1) + "\"/><origin xyz=\"0 0 0.001\" rpy=\"0 0 0\"/></joint>";
  chain += "</robot>";
  const Model m = Model::fromUrdfString(chain, "chain.urdf");
  EXPECT_NEAR(m.totalMass(), 0.001 * (n + 1), 1e-9);
  EXPECT_EQ(m.nbodies(), 1u);
  // Elements nested 5,000 deep (tinyxml's recursive parser overflowed): refused before parsing.
  std::string nested = "<robot name=\"r\"><link name=\"a\">";
  for (int i = 0; i < 5000; ++i) nested += "<x>";
  for (int i = 0; i < 5000; ++i) nested += "</x>";
  nested += "</link></robot>";
  EXPECT_NE(errorOf(nested).find("XML elements nested more than 64 deep"), std::string::npos) << errorOf(nested);
}
