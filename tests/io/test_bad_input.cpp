// Bad input never crashes and never ends as exit 1 ("internal error"): every class of issue 10 §2
// run through the built CLI (as the unprivileged user when root, in a temporary folder), with the
// exact exit code and the message that names the file and the field. docs/reliability.md lists
// the same classes. Tampering with a solve's output gives `check` exit 6 (2 for malformed files).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "contacto/io/csv.hpp"
#include "contacto/io/json_file.hpp"
#include "io_test_paths.hpp"
#include "testing/cli.hpp"
#include "testing/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using contacto::testing::CliOptions;
using contacto::testing::CliResult;
using contacto::testing::readText;
using contacto::testing::shellQuote;
using contacto::testing::TempDir;
using contacto::testing::writeText;

std::string dataDir() { return contacto::testing::sourceRoot().string() + "/data/"; }

/// The flagship scenario's text with absolute data paths.
std::string flagship() {
  std::string text = readText(contacto::testing::examplesDir() / "hrp2_double_support.yaml");
  for (std::string::size_type p; (p = text.find("../data/")) != std::string::npos;) text.replace(p, 8, dataDir());
  return text;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not found";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

struct CliSandbox {
  TempDir dir{"bad_input"};
  CliResult operator()(const std::string& args) const {
    CliOptions o;
    o.unprivileged_in = &dir;
    return contacto::testing::runCli(args, o);
  }
  std::string path(const std::string& name) const { return shellQuote((dir / name).string()); }
};

/// Exit code `code` and every fragment in stderr; never a crash, never "internal error".
void expectExit(const CliResult& r, int code, const std::vector<std::string>& fragments, const std::string& what) {
  EXPECT_EQ(r.code, code) << what << ": " << r.all();
  EXPECT_EQ(r.signal, 0) << what << ": killed by signal " << r.signal;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << what << ": " << r.err;
  for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << what << ": '" << f << "' not in: " << r.err;
}

/// `solve` of a scenario text: exit 2 with the fragments, no output folder.
void expectBadScenario(const std::string& text, const std::vector<std::string>& fragments, const std::string& args = "") {
  CliSandbox run;
  writeText(run.dir / "bad.yaml", text);
  const CliResult r = run("solve " + run.path("bad.yaml") + " --quiet --no-figures --out " + run.path("out") + " " + args);
  expectExit(r, 2, fragments, fragments.empty() ? args : fragments.front());
  EXPECT_FALSE(fs::exists(run.dir / "out"));
}

}  // namespace

TEST(BadInput, CommandLineNumbersAndNamesOutOfRange) {
  CONTACTO_REQUIRE_CLI();
  const std::string s = flagship();
  expectBadScenario(s, {"--mu: expected a number > 0 (a friction coefficient in [1e-6, 1000]), got 1e+308"}, "--mu 1e308");
  expectBadScenario(s, {"--mu: expected a number > 0", "got 0"}, "--mu 0");
  expectBadScenario(s, {"--formulation: expected one of continuous-min", "got ''"}, "--formulation ''");
}

TEST(BadInput, ScenarioNumbersBeyondTheirBounds) {
  CONTACTO_REQUIRE_CLI();
  const std::string s = flagship();
  expectBadScenario(replaced(s, "mu: 0.7", "mu: 1e308"), {"bad.yaml: contacts.mu: expected a friction coefficient in [1e-06, 1000], got 1e308"});
  expectBadScenario(replaced(s, "mu: 0.7", "mu: 1e-300"), {"bad.yaml: contacts.mu: expected a friction coefficient in [1e-06, 1000], got 1e-300"});
  expectBadScenario(replaced(s, "rate: 1000", "rate: 9e18"), {"bad.yaml: output.rate: expected a rate <= 100000 Hz, got 9e18"});
  expectBadScenario(replaced(s, "duration: 2.2", "duration: 1e6"),
                    {"bad.yaml: motion.generated.duration: expected a duration <= 600 s"});
  expectBadScenario(replaced(s, "  max_length: 0.2", "  max_length: 1e-6"),
                    {"bad.yaml: intervals.max_length: expected a length >= duration / 20000"});
  expectBadScenario(replaced(s, "    duration: 2.2", "    duration: 2.2\n    keyframe_step: 1e-9"),
                    {"bad.yaml: motion.generated.keyframe_step: expected a step >= duration / 20000"});
  expectBadScenario(replaced(s, "  control_points: 20", "  control_points: 1000000"),
                    {"bad.yaml: forces.control_points: expected an integer in [4, 5000]"});
  expectBadScenario(replaced(s, "position: [0.0, 0.0, 0.648702]", "position: [1e7, 0.0, 0.648702]"),
                    {"bad.yaml: robot.base_pose.position: expected a position within 1000 m"});
}

TEST(BadInput, PathsThatAreTooLongFoldersOrDevices) {
  CONTACTO_REQUIRE_CLI();
  const std::string s = flagship();
  const std::string urdf = dataDir() + "robots/hrp2/hrp2.urdf", contacts = dataDir() + "robots/hrp2/contacts.yaml";
  const std::string long_name = "/tmp/" + std::string(5000, 'x') + ".urdf";
  expectBadScenario(replaced(s, urdf, long_name), {"bad.yaml: robot.urdf: path of 5010 characters; at most 4095 accepted"});
  expectBadScenario(replaced(s, contacts, long_name), {"bad.yaml: contacts.file: path of 5010 characters; at most 4095 accepted"});
  // An endless device (reading it would never end) and a folder.
  expectBadScenario(replaced(s, dataDir() + "robots/hrp2/halfsitting.yaml", "/dev/zero"),
                    {"bad.yaml: robot.posture: '/dev/zero' is not a regular file"});
  expectBadScenario(replaced(s, dataDir() + "robots/hrp2/halfsitting.yaml", dataDir() + "robots/hrp2"),
                    {"bad.yaml: robot.posture:", "is a folder, expected a file"});
}

TEST(BadInput, MalformedYamlNestingAndDuplicateKeys) {
  CONTACTO_REQUIRE_CLI();
  expectBadScenario(std::string(5000, '[') + std::string(5000, ']'), {"bad.yaml", "malformed YAML"});
  expectBadScenario(replaced(flagship(), "  max_iterations: 500", "  max_iterations: 500\n  max_iterations: 50"),
                    {"bad.yaml: solver.max_iterations: duplicate field"});
}

TEST(BadInput, InfoOnBadUrdfsPosturesAndRoots) {
  CONTACTO_REQUIRE_CLI();
  CliSandbox run;
  const std::string hrp2 = shellQuote(dataDir() + "robots/hrp2/hrp2.urdf");
  writeText(run.dir / "dup.yaml", "RLEG_JOINT0: 0.1\nRLEG_JOINT1: 0\nRLEG_JOINT0: 0.2\n");
  expectExit(run("info " + hrp2 + " --posture " + run.path("dup.yaml")), 2,
             {"dup.yaml: line 3: joint 'RLEG_JOINT0': duplicate key (first given on line 1)"}, "duplicate posture key");
  expectExit(run("info " + hrp2 + " --posture " + shellQuote(run.dir.path.string())), 2,
             {"posture file", "is a folder, expected a file"}, "posture folder");
  // "RLEG_JOINT0: 0.1" in UTF-16 LE with its byte-order mark.
  std::string utf16 = "\xFF\xFE";
  for (char c : std::string("RLEG_JOINT0: 0.1\n")) utf16 += std::string(1, c) + '\0';
  writeText(run.dir / "utf16.yaml", utf16);
  expectExit(run("info " + hrp2 + " --posture " + run.path("utf16.yaml")), 2, {"utf16.yaml: is UTF-16 text; expected UTF-8"},
             "UTF-16 posture");
  expectExit(run("info " + hrp2 + " --root ''"), 2, {"--root: empty link name"}, "--root ''");
  expectExit(run("info " + hrp2 + " --posture ''"), 2, {"posture file: empty file name"}, "--posture ''");
  expectExit(run("info /dev/zero"), 2, {"URDF file /dev/zero: is not a regular file"}, "URDF device");

  const std::string one_link = "<robot name=\"r\"><link name=\"a\"><inertial><origin xyz=\"ORIGIN\" rpy=\"0 0 0\"/>"
                               "<mass value=\"1\"/><inertia ixx=\"IXX\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/>"
                               "</inertial></link></robot>";
  writeText(run.dir / "far.urdf", replaced(replaced(one_link, "ORIGIN", "1e308 0 0"), "IXX", "0.1"));
  expectExit(run("info " + run.path("far.urdf")), 2, {"far.urdf: link 'a': <inertial>: <origin xyz> farther than 10000 m"},
             "inertial origin 1e308");
  writeText(run.dir / "triangle.urdf", replaced(replaced(one_link, "ORIGIN", "0 0 0"), "IXX", "0.3"));
  expectExit(run("info " + run.path("triangle.urdf")), 2, {"triangle.urdf: link 'a'", "violate the triangle inequality"},
             "triangle inequality");

  // 20,000 links in a chain: fine (iterative walk); elements nested 20,000 deep: refused, no crash.
  std::string chain = "<robot name=\"chain\"><link name=\"l0\"/>";
  for (int i = 1; i <= 20000; ++i)
    chain += "<link name=\"l" + std::to_string(i) + "\"/><joint name=\"j" + std::to_string(i) +
             "\" type=\"revolute\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" + std::to_string(i) +
             "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  writeText(run.dir / "chain.urdf", chain + "</robot>");
  const CliResult c = run("info " + run.path("chain.urdf"));
  expectExit(c, 0, {}, "20,000-link chain");
  EXPECT_NE(c.out.find("dof          20000 independent joint coordinates"), std::string::npos);
  std::string nested = "<robot name=\"r\"><link name=\"a\">";
  for (int i = 0; i < 20000; ++i) nested += "<x>";
  for (int i = 0; i < 20000; ++i) nested += "</x>";
  writeText(run.dir / "nested.urdf", nested + "</link></robot>");
  expectExit(run("info " + run.path("nested.urdf")), 2, {"nested.urdf: XML elements nested more than 64 deep"}, "nesting");
}

TEST(BadInput, CsvMotionTimesBeyondTheirBounds) {
  CONTACTO_REQUIRE_CLI();
  CliSandbox run;
  std::string csv = "t,base.x,base.y,base.z,base.qw,base.qx,base.qy,base.qz\n";
  for (int i = 0; i < 50; ++i) csv += std::to_string(1e300 * (1 + i)) + ",0,0,0.648702,1,0,0,0\n";
  writeText(run.dir / "huge.csv", csv);
  std::string text = flagship();
  const auto a = text.find("  generated:"), b = text.find("forces:");
  text.replace(a, b - a, "  csv:\n    file: " + (run.dir / "huge.csv").string() + "\n");
  writeText(run.dir / "bad.yaml", text);
  expectExit(run("solve " + run.path("bad.yaml") + " --quiet --out " + run.path("out")), 2,
             {"bad.yaml: motion.csv.file:", "huge.csv:2", "expected |t| <= 1e6 s"}, "CSV times 1e300");
}

namespace {

/// One solved output (the flagship at 100 Hz), copied for every tampering.
class Tampering : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!contacto::testing::cliAvailable()) return;
    solved_ = new CliSandbox;
    writeText(solved_->dir / "s.yaml", replaced(flagship(), "rate: 1000", "rate: 100"));
    const CliResult r = (*solved_)("solve " + solved_->path("s.yaml") + " --quiet --no-figures --out " + solved_->path("out"));
    ASSERT_EQ(r.code, 0) << r.all();
  }
  static void TearDownTestSuite() {
    delete solved_;
    solved_ = nullptr;
  }
  void SetUp() override { CONTACTO_REQUIRE_CLI(); }

  /// Copies the output, applies `tamper` to the copy, runs check on it.
  CliResult checkTampered(const std::function<void(const fs::path&)>& tamper) {
    const fs::path copy = work_.dir / "copy";
    fs::remove_all(copy);
    fs::copy(solved_->dir / "out", copy);
    tamper(copy);
    return work_("check " + shellQuote(copy.string()));
  }
  static void editJson(const fs::path& file, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = contacto::io::readJson(file);
    edit(j);
    writeText(file, j.dump(2));
  }

  static CliSandbox* solved_;
  CliSandbox work_;
};
CliSandbox* Tampering::solved_ = nullptr;

}  // namespace

TEST_F(Tampering, UntouchedOutputPasses) {
  const CliResult r = checkTampered([](const fs::path&) {});
  expectExit(r, 0, {}, "untouched");
}

TEST_F(Tampering, EveryReportedFactIsVerified) {
  struct Case {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
    const char* row;
  };
  const Case cases[] = {
      {"dense_check.passed", [](nlohmann::json& j) { j["dense_check"]["passed"] = false; }, "dense_check.passed"},
      {"fed_residual_limit", [](nlohmann::json& j) { j["dense_check"]["fed_residual_limit"] = 1.0; }, "fed_residual_limit"},
      {"margin_limit", [](nlohmann::json& j) { j["dense_check"]["margin_limit"] = -1.0; }, "margin_limit"},
      {"contact point", [](nlohmann::json& j) { j["contacts"][0]["points"][0][0] = 0.5; }, "contact points"},
      {"normal", [](nlohmann::json& j) { j["contacts"][1]["inward_normal"][2] = 0.9; }, "contact normals"},
      {"mass_kg", [](nlohmann::json& j) { j["mass_kg"] = j["mass_kg"].get<double>() + 1.0; }, "mass_kg"},
      {"weight_n", [](nlohmann::json& j) { j["weight_n"] = j["weight_n"].get<double>() * 1.01; }, "weight_n"},
      {"min_cone_margin", [](nlohmann::json& j) { j["dense_check"]["min_cone_margin"] = 1e3; }, "min cone margin"},
  };
  for (const Case& c : cases) {
    const CliResult r = checkTampered([&](const fs::path& d) { editJson(d / "report.json", c.edit); });
    EXPECT_EQ(r.code, 6) << c.what << ": " << r.all();
    EXPECT_NE(r.out.find(c.row), std::string::npos) << c.what << ": " << r.out;
  }
  const CliResult rate = checkTampered(
      [](const fs::path& d) { editJson(d / "solution.json", [](nlohmann::json& j) { j["output_rate_hz"] = 50.0; }); });
  EXPECT_EQ(rate.code, 6) << rate.all();
  EXPECT_NE(rate.out.find("output_rate_hz"), std::string::npos) << rate.out;
}

TEST_F(Tampering, SurfaceForcesAreCompared) {
  const CliResult one_newton = checkTampered([](const fs::path& d) {
    auto t = contacto::io::readCsv(d / "surface_forces.csv");
    t.values(100, 3) += 1.0;  // the first point's f_n at t = 1 s
    std::ofstream f(d / "surface_forces.csv", std::ios::binary | std::ios::trunc);
    contacto::io::writeCsv(f, t);
  });
  EXPECT_EQ(one_newton.code, 6) << one_newton.all();
  EXPECT_NE(one_newton.out.find("surface_forces.csv forces"), std::string::npos) << one_newton.out;
  expectExit(checkTampered([](const fs::path& d) { writeText(d / "surface_forces.csv", ""); }), 2,
             {"surface_forces.csv: empty CSV file"}, "empty surface_forces.csv");
  expectExit(checkTampered([](const fs::path& d) { writeText(d / "surface_forces.csv", "garbage\n1,2\n"); }), 2,
             {"surface_forces.csv"}, "garbage surface_forces.csv");
}

TEST_F(Tampering, MalformedJsonIsExitTwoNamingTheField) {
  expectExit(checkTampered([](const fs::path& d) {
               editJson(d / "report.json", [](nlohmann::json& j) { j["contacts"][0]["mu"] = "0.7"; });
             }),
             2, {"report.json: contacts[0].mu: expected a number"}, "mu a string");
  expectExit(checkTampered([](const fs::path& d) {
               editJson(d / "report.json", [](nlohmann::json& j) { j["contacts"][0].erase("mu"); });
             }),
             2, {"report.json: contacts[0].mu: required field is missing"}, "mu missing");
  expectExit(checkTampered([](const fs::path& d) {
               editJson(d / "solution.json", [](nlohmann::json& j) { j["extra"] = 1; });
             }),
             2, {"solution.json: extra: unknown field"}, "unknown key");
  expectExit(checkTampered([](const fs::path& d) {
               editJson(d / "report.json", [](nlohmann::json& j) { j["status"] = "great"; });
             }),
             2, {"report.json: status: unknown solver status 'great'"}, "status");
  expectExit(checkTampered([](const fs::path& d) { writeText(d / "report.json", std::string(100000, '[')); }), 2,
             {"report.json: malformed JSON"}, "deep JSON");
}
