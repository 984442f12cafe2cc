// Bad input: clear InputError naming the file and the link / joint.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "testing/temp_dir.hpp"

#include "contacto/core/error.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "testing/data.hpp"

using namespace contacto;

namespace {

using contacto::testing::TempDir;

std::string robot(const std::string& body_inertial, const std::string& extra = "") {
  return R"(<robot name="r">
  <link name="base"/>
  <link name="arm">)" + body_inertial + R"(</link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>)" + extra + "\n</robot>";
}

const std::string kGoodInertial =
    R"(<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)";

/// Runs f, expects an InputError whose message contains every needle.
template <class F>
void expectInputError(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const std::string& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
  }
}

}  // namespace

TEST(Errors, GoodSmallRobotLoads) {
  TempDir dir;
  const Model m = Model::fromUrdfFile(dir.write("good.urdf", robot(kGoodInertial)));
  EXPECT_EQ(m.nq(), 1);
  EXPECT_DOUBLE_EQ(m.totalMass(), 1.0);
  // "base" has no <inertial>: it has no mass.
  EXPECT_EQ(m.links()[m.linkIndex("base")].mass, 0.0);
  EXPECT_EQ(m.links()[m.linkIndex("arm")].mass, 1.0);
}

TEST(Errors, NonFiniteInertial) {
  TempDir dir;
  const std::string p = dir.write(
      "nan_mass.urdf",
      robot(R"(<inertial><mass value="nan"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  expectInputError([&] { Model::fromUrdfFile(p); }, {p, "'arm'", "mass value=\"nan\"", "finite number"});
  const std::string q = dir.write(
      "inf_inertia.urdf",
      robot(R"(<inertial><mass value="1"/><inertia ixx="inf" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  expectInputError([&] { Model::fromUrdfFile(q); }, {q, "'arm'", "ixx=\"inf\""});
  const std::string r = dir.write(
      "bad_origin.urdf",
      robot(R"(<inertial><origin xyz="0 nan 0"/><mass value="1"/>)"
            R"(<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  expectInputError([&] { Model::fromUrdfFile(r); }, {r, "'arm'", "xyz=\"0 nan 0\"", "3 finite numbers"});
  const std::string s = dir.write(
      "comma.urdf",
      robot(R"(<inertial><mass value="1,5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  expectInputError([&] { Model::fromUrdfFile(s); }, {s, "'arm'", "1,5"});
  // Exponents and surrounding spaces are numbers.
  EXPECT_NO_THROW(Model::fromUrdfFile(dir.write(
      "ok.urdf",
      robot(R"(<inertial><origin xyz=" 0 1e-3  0 "/><mass value=" 2.5e0 "/>)"
            R"(<inertia ixx="1e-1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"))));
}

TEST(Errors, MasslessLinkWithIndefiniteInertia) {
  TempDir dir;
  const std::string p = dir.write(
      "massless_bad_inertia.urdf",
      robot(R"(<inertial><mass value="0"/><inertia ixx="-0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  expectInputError([&] { Model::fromUrdfFile(p); }, {p, "arm", "positive semi-definite"});
}

TEST(Errors, MissingFile) {
  expectInputError([] { Model::fromUrdfFile("/nonexistent/dir/robot.urdf"); }, {"/nonexistent/dir/robot.urdf"});
}

TEST(Errors, MalformedXml) {
  TempDir dir;
  const std::string p = dir.write("broken.urdf", "<robot name=\"r\"><link name=\"a\"></robot");
  expectInputError([&] { Model::fromUrdfFile(p); }, {p});
}

TEST(Errors, UnknownLinkInJoint) {
  TempDir dir;
  const std::string extra = R"(
  <joint name="j2" type="fixed"><parent link="arm"/><child link="ghost"/></joint>)";
  const std::string p = dir.write("unknown_link.urdf", robot(kGoodInertial, extra));
  expectInputError([&] { Model::fromUrdfFile(p); }, {p, "ghost"});
}

TEST(Errors, NegativeMass) {
  TempDir dir;
  const std::string p = dir.write(
      "negative_mass.urdf",
      robot(R"(<inertial><mass value="-2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  expectInputError([&] { Model::fromUrdfFile(p); }, {p, "arm", "negative mass"});
}

TEST(Errors, NonPositiveDefiniteInertia) {
  TempDir dir;
  const std::string p = dir.write(
      "bad_inertia.urdf",
      robot(R"(<inertial><mass value="1"/><inertia ixx="0.1" ixy="0.2" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  expectInputError([&] { Model::fromUrdfFile(p); }, {p, "arm", "positive semi-definite"});
}

TEST(Errors, MimicOfUnknownJoint) {
  TempDir dir;
  const std::string extra = R"(
  <link name="finger"/>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="finger"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="nope" multiplier="2"/></joint>)";
  const std::string p = dir.write("mimic.urdf", robot(kGoodInertial, extra));
  expectInputError([&] { Model::fromUrdfFile(p); }, {p, "j2", "nope"});
}

TEST(Errors, FloatingJointRejected) {
  TempDir dir;
  const std::string extra = R"(
  <link name="free"/>
  <joint name="fly" type="floating"><parent link="arm"/><child link="free"/></joint>)";
  const std::string p = dir.write("floating.urdf", robot(kGoodInertial, extra));
  expectInputError([&] { Model::fromUrdfFile(p); }, {p, "fly"});
}

TEST(Errors, UnknownRootLinkAndJointNames) {
  TempDir dir;
  const std::string p = dir.write("good.urdf", robot(kGoodInertial));
  const Model m = Model::fromUrdfFile(p);
  expectInputError([&] { FixedRoot(m, "foot", Eigen::Isometry3d::Identity()); }, {p, "foot"});
  expectInputError([&] { m.jointIndex("j9"); }, {p, "j9"});
  expectInputError([&] { m.linkIndex("hand"); }, {p, "hand"});
}

TEST(Errors, PostureFiles) {
  TempDir dir;
  const Model m = Model::fromUrdfFile(dir.write("good.urdf", robot(kGoodInertial)));
  const std::string unknown = dir.write("unknown.yaml", "j1: 0.5\nknee: 0.1\n");
  expectInputError([&] { loadPosture(m, unknown); }, {unknown, "knee", "line 2"});
  const std::string nan = dir.write("nan.yaml", "j1: abc\n");
  expectInputError([&] { loadPosture(m, nan); }, {nan, "j1", "number"});
  const std::string list = dir.write("list.yaml", "- 1\n- 2\n");
  expectInputError([&] { loadPosture(m, list); }, {list});
  expectInputError([&] { loadPosture(m, "/nonexistent/posture.yaml"); }, {"/nonexistent/posture.yaml"});
  const Eigen::VectorXd q = loadPosture(m, dir.write("ok.yaml", "j1: 0.25  # comment\n"));
  EXPECT_DOUBLE_EQ(q[0], 0.25);
}

TEST(Errors, MimicPostureMustAgreeWithMaster) {
  const Model m = Model::fromUrdfFile(contacto::testing::robotFile("jvrc1", "jvrc1.urdf"));
  EXPECT_NO_THROW(parsePosture(m, "R_UTHUMB: 0.1\nR_LTHUMB: 0.3\n", "ok"));  // multiplier 3
  expectInputError([&] { parsePosture(m, "R_UTHUMB: 0.1\nR_LTHUMB: 0.2\n", "bad.yaml"); }, {"bad.yaml", "R_LTHUMB"});
}
