// `contacto motion`: the built command line, run as a user would. Its printed dense check must
// meet the paper's band, and the CSV it writes must be the motion (compared with a motion generated
// in this process at a 1 kHz grid). Skipped when the CLI is not built (CONTACTO_BUILD_APPS=OFF).
#include <array>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "contacto/motion/motion_csv.hpp"
#include "robot_fixture.hpp"
#include "testing/cli.hpp"
#include "testing/temp_dir.hpp"

using namespace contacto;
using contacto::motion_testing::robot;
using contacto::motion_testing::shippedMotion;

namespace {

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

/// Runs `contacto <args>` (as the unprivileged user owning `dir` when root).
RunResult run(const std::string& args, const contacto::testing::TempDir* dir = nullptr) {
  contacto::testing::CliOptions o;
  o.unprivileged_in = dir;
  const contacto::testing::CliResult c = contacto::testing::runCli(args, o);
  return {c.code, c.out + c.err};
}

}  // namespace

TEST(MotionCommand, GeneratesPrintsTheDenseCheckAndWritesTheMotion) {
  CONTACTO_REQUIRE_CLI();
  const std::string name = "hrp2_single_support_lower_com";
  const contacto::testing::TempDir dir("cli_motion");
  const auto csv = dir / "motion.csv";
  const RunResult r = run("motion " + name + " --csv " + contacto::testing::shellQuote(csv.string()) + " --step 0.01", &dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Held bodies: the left sole (6D) and the right wrist (orientation only), each within the band.
  const std::regex held(R"(held (\S+)\s+position drift (\S+) m, orientation drift (\S+) rad)");
  int held_lines = 0;
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), held); it != std::sregex_iterator(); ++it) {
    ++held_lines;
    EXPECT_LE(std::stod((*it)[2]), 1e-4) << (*it)[0];
    EXPECT_LE(std::stod((*it)[3]), 1e-3) << (*it)[0];
  }
  EXPECT_EQ(held_lines, 2) << r.output;
  EXPECT_NE(r.output.find("RARM_LINK6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(orientation only)"), std::string::npos) << r.output;
  std::smatch samples;
  ASSERT_TRUE(std::regex_search(r.output, samples, std::regex(R"(dense check\s+(\d+) samples)"))) << r.output;
  EXPECT_GE(std::stoi(samples[1]), 2200);  // >= 1 kHz over 2.2 s

  // The CSV is the motion: reload it (same knots) and compare with an in-process generation.
  ASSERT_TRUE(std::filesystem::exists(csv));
  const GeneratedMotion& g = shippedMotion(name);
  MotionCsvLoadOptions o;
  o.root_link = g.motion.root_link;
  o.spline.degree = g.motion.trajectory.degree();
  o.spline.control_points = g.motion.trajectory.numControlPoints();
  const JointMotion back = loadMotionCsv(robot("hrp2").model, csv.string(), o);
  double e = 0.0;
  const double T = g.motion.duration();
  for (int i = 0; i <= 2200; ++i)
    e = std::max(e, (back.position(T * i / 2200) - g.motion.position(T * i / 2200)).cwiseAbs().maxCoeff());
  EXPECT_LT(e, 1e-9);
}

TEST(MotionCommand, UnknownMotionIsABadInputExitNamingTheChoices) {
  CONTACTO_REQUIRE_CLI();
  const RunResult r = run("motion hrp2_walk");
  EXPECT_EQ(r.exit_code, 2) << r.output;  // kExitBadInput
  EXPECT_NE(r.output.find("shipped motion 'hrp2_walk'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hrp2_sway_com"), std::string::npos) << r.output;
  const RunResult s = run("motion hrp2_lower_com --step -1");
  EXPECT_EQ(s.exit_code, 2) << s.output;
}
