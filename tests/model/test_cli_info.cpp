// `contacto info` end to end: runs the built CLI (path from CMake: CONTACTO_CLI_PATH) and checks
// its figures against data/robots/*/SOURCE.md (mass, DoF, joint counts, half-sitting CoM) and its
// bad-input behaviour (exit code 2 and a message naming the file or the link).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>


#include <gtest/gtest.h>

#include "testing/cli.hpp"
#include "testing/data.hpp"
#include "testing/temp_dir.hpp"

namespace {

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

/// Runs `contacto <args>`: stdout and stderr together.
CliRun runCli(const std::string& args) {
  const contacto::testing::CliResult c = contacto::testing::runCli(args);
  return {c.code, c.out + c.err};
}

/// The numbers after `label` on the last line starting with it ("mass         56.037 kg" -> 56.037; a vector line
/// "CoM          (0.1, 0.2, 0.3) m in the frame of X" -> its three coordinates).
std::vector<double> numbersOnLine(const std::string& text, const std::string& label) {
  std::vector<double> v;
  const std::regex line("(^|\n)" + label + " +([^\n]*)");
  // The last line starting with the label (the link table also starts lines with link names).
  std::string rest;
  bool found = false;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator(); ++it) {
    rest = (*it)[2];
    found = true;
  }
  if (!found) return v;
  // "(x, y, z) m in the frame of LINK5": only the parenthesised numbers.
  if (!rest.empty() && rest[0] == '(') rest = rest.substr(0, rest.find(')'));
  const std::regex number("-?[0-9]+(\\.[0-9]+)?");
  for (auto it = std::sregex_iterator(rest.begin(), rest.end(), number); it != std::sregex_iterator(); ++it)
    v.push_back(std::stod(it->str()));
  return v;
}

class CliInfo : public ::testing::Test {
 protected:
  void SetUp() override { CONTACTO_REQUIRE_CLI(); }
  CliRun run(const std::string& args) { return runCli(args); }
};

using contacto::testing::robotFile;

}  // namespace

TEST_F(CliInfo, Hrp2FiguresMatchSourceMd) {
  // SOURCE.md: 56.037 kg, 30 revolute joints (no fixed, no mimic), 31 links; at half-sitting with
  // BODY at (0, 0, 0.648702) the CoM is (0.013, 0.002, 0.809) and the soles are at z = 0, 0.105 m
  // below the ankle frames RLEG_LINK5 / LLEG_LINK5 (flat: identity orientation).
  const CliRun r = run("info " + robotFile("hrp2", "hrp2.urdf") + " --posture " + robotFile("hrp2", "halfsitting.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto mass = numbersOnLine(r.output, "mass");
  ASSERT_EQ(mass.size(), 1u) << r.output;
  EXPECT_NEAR(mass[0], 56.037, 1e-3);
  const auto dof = numbersOnLine(r.output, "dof");
  ASSERT_EQ(dof.size(), 1u) << r.output;
  EXPECT_EQ(dof[0], 30);
  const auto joints = numbersOnLine(r.output, "joints");  // total, moving, mimic, fixed
  ASSERT_EQ(joints.size(), 4u) << r.output;
  EXPECT_EQ(joints[0], 30);
  EXPECT_EQ(joints[1], 30);
  EXPECT_EQ(joints[2], 0);
  EXPECT_EQ(joints[3], 0);
  const auto links = numbersOnLine(r.output, "links");
  ASSERT_GE(links.size(), 1u) << r.output;
  EXPECT_EQ(links[0], 31);
  const auto com = numbersOnLine(r.output, "CoM");  // in the frame of BODY, placed at the origin
  ASSERT_EQ(com.size(), 3u) << r.output;
  EXPECT_NEAR(com[0], 0.013, 5e-4 + 5e-5);
  EXPECT_NEAR(com[1], 0.002, 5e-4 + 5e-5);
  EXPECT_NEAR(com[2] + 0.648702, 0.809, 5e-4 + 5e-5);
  // The joint table: RLEG_JOINT3 (the knee) with the velocity limit 3 rad/s (SOURCE.md: velmax).
  const std::regex limitLine("RLEG_JOINT3 +revolute +RLEG_LINK2 -> RLEG_LINK3 +(-?[0-9.]+) +(-?[0-9.]+) +3\\.0000 ");
  EXPECT_TRUE(std::regex_search(r.output, limitLine)) << r.output;

  // Rooted at the right ankle: the CoM is 0.809 - 0.105 above the ankle frame.
  const CliRun s = run("info " + robotFile("hrp2", "hrp2.urdf") + " --posture " + robotFile("hrp2", "halfsitting.yaml") +
                    " --root RLEG_LINK5");
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const auto comFoot = numbersOnLine(s.output, "CoM");
  ASSERT_EQ(comFoot.size(), 3u) << s.output;
  EXPECT_NEAR(comFoot[2], 0.809 - 0.105, 5e-4 + 5e-5);
  const auto base = numbersOnLine(s.output, "BODY");  // the URDF root's position in the ankle frame
  ASSERT_EQ(base.size(), 3u) << s.output;
  EXPECT_NEAR(base[2], 0.648702 - 0.105, 1e-4);
}

TEST_F(CliInfo, Jvrc1CountsMimicAndFixedJoints) {
  // SOURCE.md: 60 links (45 with mass), 59 joints = 34 independent + 10 mimic + 15 fixed, 62.400 kg.
  const CliRun r = run("info " + robotFile("jvrc1", "jvrc1.urdf"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NEAR(numbersOnLine(r.output, "mass").at(0), 62.400, 1e-3);
  EXPECT_EQ(numbersOnLine(r.output, "dof").at(0), 34);
  const auto joints = numbersOnLine(r.output, "joints");
  ASSERT_EQ(joints.size(), 4u) << r.output;
  EXPECT_EQ(joints[0], 59);
  EXPECT_EQ(joints[1], 44);
  EXPECT_EQ(joints[2], 10);
  EXPECT_EQ(joints[3], 15);
  const auto links = numbersOnLine(r.output, "links");
  ASSERT_GE(links.size(), 2u) << r.output;
  EXPECT_EQ(links[0], 60);
  EXPECT_EQ(links[1], 45);
}

TEST_F(CliInfo, BadInputExitsWithCode2AndNamesTheFile) {
  const contacto::testing::TempDir tmp("cli_info");
  const std::filesystem::path& dir = tmp.path;
  const std::string missing = (dir / "missing.urdf").string();
  CliRun r = run("info " + missing);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;

  const std::string broken = (dir / "broken.urdf").string();
  std::ofstream(broken) << "<robot name=\"r\"><link name=\"a\"></robot";
  r = run("info " + broken);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(broken), std::string::npos) << r.output;

  const std::string negative = (dir / "negative.urdf").string();
  std::ofstream(negative) << R"(<robot name="r"><link name="base"/><link name="arm"><inertial><mass value="-1"/>)"
                          << R"(<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>)"
                          << R"(<joint name="j" type="continuous"><parent link="base"/><child link="arm"/>)"
                          << R"(<axis xyz="0 0 1"/></joint></robot>)";
  r = run("info " + negative);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(negative), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'arm'"), std::string::npos) << r.output;

  r = run("info " + robotFile("hrp2", "hrp2.urdf") + " --root NO_SUCH_LINK");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("NO_SUCH_LINK"), std::string::npos) << r.output;

  r = run("info");  // missing argument: a usage error
  EXPECT_EQ(r.exit_code, 2) << r.output;
}
