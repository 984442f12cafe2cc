// `contacto certify DIR` and `certify: true` end to end (the built CLI, as the unprivileged user,
// in a temporary folder): the flagship is certified (exit 0) and report.json carries the
// certificate, whose proven bound is below the dense check's sampled minimum; an optimized
// motion's trajectory families agree with its dense trajectory check; a bad `certify:` value is a
// scenario error (exit 2); a missing folder is exit 2.
#include <filesystem>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "contacto/core/error.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/solution_folder.hpp"
#include "io_test_paths.hpp"
#include "testing/cli.hpp"

namespace {

namespace fs = std::filesystem;
using contacto::testing::examplesDir;
using contacto::testing::readText;
using contacto::testing::TempDir;

std::string quote(const std::string& s) { return contacto::testing::shellQuote(s); }

contacto::testing::CliResult run(const std::string& args, const TempDir& dir) {
  contacto::testing::CliOptions o;
  o.unprivileged_in = &dir;
  return contacto::testing::runCli(args, o);
}

std::string flagshipWithCertify(const std::string& certify_line) {
  std::string text = readText(examplesDir() / "hrp2_double_support.yaml");
  const std::string data = (examplesDir() / ".." / "data").lexically_normal().string() + "/";
  for (std::string::size_type p; (p = text.find("../data/")) != std::string::npos;) text.replace(p, 8, data);
  return text + "\n" + certify_line + "\n";
}

TEST(CertifyCli, CertifyTrueAddsTheCertificateAndCertifyDirAgrees) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_certify");
  const fs::path scenario = dir.path / "flagship.yaml", out = dir.path / "out";
  std::ofstream(scenario) << flagshipWithCertify("certify: true");
  const auto solve = run("solve " + quote(scenario.string()) + " --out " + quote(out.string()) + " --quiet --no-figures", dir);
  ASSERT_EQ(solve.code, 0) << solve.all();
  EXPECT_NE(solve.out.find("certificate   certified"), std::string::npos) << solve.out;
  const nlohmann::json report = nlohmann::json::parse(readText(out / "report.json"));
  ASSERT_TRUE(report.contains("certificate"));
  const auto& c = report["certificate"];
  EXPECT_EQ(c["verdict"], "certified");
  EXPECT_EQ(c["intervals"].get<int>(), report["intervals"].get<int>());
  const double proven = c["min_cone_margin_bound"]["value"].get<double>();
  EXPECT_GT(proven, 0.0);
  EXPECT_LE(proven, report["dense_check"]["min_cone_margin"].get<double>() + 1e-9);
  EXPECT_LE(c["max_fed_residual_bound"].get<double>(), c["fed_residual_limit"].get<double>());
  EXPECT_EQ(c["per_interval"].size(), c["intervals"].get<std::size_t>());

  const auto cert = run("certify " + quote(out.string()), dir);
  EXPECT_EQ(cert.code, 0) << cert.all();
  EXPECT_NE(cert.out.find("certified: every constraint holds"), std::string::npos) << cert.out;
  // --json - prints the same certificate as JSON.
  const auto js = run("certify " + quote(out.string()) + " --json -", dir);
  EXPECT_EQ(js.code, 0);
  const nlohmann::json jc = nlohmann::json::parse(js.out);
  EXPECT_NEAR(jc["min_cone_margin_bound"]["value"].get<double>(), proven, 1e-9 * std::abs(proven));
  // --json FILE writes a new file, and refuses an existing one.
  const fs::path jf = dir.path / "cert.json";
  EXPECT_EQ(run("certify " + quote(out.string()) + " --json " + quote(jf.string()), dir).code, 0);
  EXPECT_TRUE(fs::exists(jf));
  EXPECT_EQ(run("certify " + quote(out.string()) + " --json " + quote(jf.string()), dir).code, 2);
}

TEST(CertifyCli, AnOptimizedMotionsLimitsTorquesAndDriftAreCertifiedAgainstItsDenseCheck) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_certify_trajopt");
  // The squat example made small (4 intervals, 1.2 s, CoM -3 cm, 100 Hz) so that it solves in
  // seconds; whether IPOPT calls it solved does not matter here: the certificate is about the
  // splines the output holds, and the report's dense trajectory check (the trajectory layer's exact
  // route, normalized time) is the independent reference.
  std::string text = readText(examplesDir() / "hrp2_squat_trajopt.yaml");
  const std::string data = (examplesDir() / ".." / "data").lexically_normal().string() + "/";
  for (std::string::size_type p; (p = text.find("../data/")) != std::string::npos;) text.replace(p, 8, data);
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"intervals: 11", "intervals: 4"},
                                 {"duration: 2.2", "duration: 1.2"},
                                 {"com_offset: [0.0, 0.0, -0.10]", "com_offset: [0.0, 0.0, -0.03]"},
                                 {"rate: 1000", "rate: 100"}}) {
    const auto p = text.find(from);
    ASSERT_NE(p, std::string::npos) << from;
    text.replace(p, from.size(), to);
  }
  const fs::path scenario = dir.path / "squat.yaml", out = dir.path / "out";
  std::ofstream(scenario) << text;
  const auto solve = run("solve " + quote(scenario.string()) + " --out " + quote(out.string()) + " --quiet --no-figures", dir);
  ASSERT_TRUE(solve.code == 0 || solve.code == 5) << solve.all();
  ASSERT_TRUE(fs::exists(out / "torques.csv"));
  const nlohmann::json report = nlohmann::json::parse(readText(out / "report.json"));
  const auto& dc = report["dense_check"];

  const auto js = run("certify " + quote(out.string()) + " --json -", dir);
  const nlohmann::json c = nlohmann::json::parse(js.out);
  ASSERT_TRUE(c.contains("trajectory")) << js.out;
  EXPECT_EQ(js.code, c["certified"].get<bool>() ? 0 : 6);
  const auto& families = c["trajectory"]["families"];
  ASSERT_EQ(families.size(), 4u);
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& f : families) by_name[f["family"].get<std::string>()] = f;
  // Sound and tight against the dense check: proven <= its exact values, and close to them.
  // Positions: against trajectory.csv's joints (100 Hz) and the URDF limits.
  const contacto::io::SolutionFolder folder = contacto::io::loadSolutionFolder(out);
  const contacto::Model& model = *folder.input.model;
  double csv_margin = 1e300;
  for (Eigen::Index r = 0; r < folder.trajectory.values.rows(); ++r)
    for (int j = 0; j < model.nq(); ++j) {
      const double q = folder.trajectory.values(r, 8 + j);
      if (std::isfinite(model.lowerLimits()[j])) csv_margin = std::min(csv_margin, q - model.lowerLimits()[j]);
      if (std::isfinite(model.upperLimits()[j])) csv_margin = std::min(csv_margin, model.upperLimits()[j] - q);
    }
  const double position = by_name["joint_position"]["min_margin_bound"]["value"].get<double>();
  EXPECT_LE(position, csv_margin + 1e-12);
  EXPECT_GE(position, csv_margin - 1e-4);
  EXPECT_EQ(dc["max_joint_limit_violation"].get<double>() > 0.0, position < 0.0);
  for (const auto& [family, ratio] : {std::pair<std::string, std::string>{"joint_velocity", "max_velocity_limit_ratio"},
                                      {"joint_torque", "max_torque_limit_ratio"}}) {
    const double proven = by_name[family]["min_margin_bound"]["value"].get<double>();
    EXPECT_LE(proven, 1.0 - dc[ratio].get<double>() + 1e-9) << family;
    EXPECT_GE(proven, 1.0 - dc[ratio].get<double>() - 1e-2) << family;
    EXPECT_EQ(by_name[family]["verdict"], "certified") << family;
  }
  const double drift = by_name["contact_drift"]["proven_max_drift_m"].get<double>();
  EXPECT_GE(drift, dc["max_contact_drift_m"].get<double>() - 1e-15);
  EXPECT_LE(drift, dc["max_contact_drift_m"].get<double>() * 1.01 + 1e-9);
  // The drift verdict follows its proven and sampled figures.
  const double drift_margin = by_name["contact_drift"]["min_margin_bound"]["value"].get<double>();
  if (drift_margin >= 0.0) {
    EXPECT_EQ(by_name["contact_drift"]["verdict"], "certified");
  }
  if (by_name["contact_drift"]["sampled_min_margin"]["value"].get<double>() < 0.0) {
    EXPECT_EQ(by_name["contact_drift"]["verdict"], "violated");
  }
  // The printed table names every family.
  const auto text_out = run("certify " + quote(out.string()), dir);
  for (const char* f : {"joint_position", "joint_velocity", "joint_torque", "contact_drift"})
    EXPECT_NE(text_out.out.find(f), std::string::npos) << text_out.out;
}

TEST(CertifyCli, BadInputIsExitTwo) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_certify_bad");
  EXPECT_EQ(run("certify " + quote((dir.path / "missing").string()), dir).code, 2);
  EXPECT_THROW(contacto::io::parseScenario(flagshipWithCertify("certify: maybe"), "x.yaml", examplesDir()),
               contacto::InputError);
  EXPECT_THROW(contacto::io::parseScenario(flagshipWithCertify("certify: {order: 9}"), "x.yaml", examplesDir()),
               contacto::InputError);
  const auto s = contacto::io::parseScenario(flagshipWithCertify("certify: {order: 3, max_depth: 2}"), "x.yaml", examplesDir());
  EXPECT_TRUE(s.certify.enabled);
  EXPECT_EQ(s.certify.order, 3);
  EXPECT_EQ(s.certify.max_depth, 2);
}

}  // namespace
