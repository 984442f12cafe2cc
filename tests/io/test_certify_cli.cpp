// `contacto certify DIR` and `certify: true` end to end (the built CLI, as the unprivileged user,
// in a temporary folder): the flagship is certified (exit 0) and report.json carries the
// certificate, whose proven bound is below the dense check's sampled minimum; a bad `certify:`
// value is a scenario error (exit 2); a missing folder is exit 2.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "contacto/core/error.hpp"
#include "contacto/io/scenario.hpp"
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
