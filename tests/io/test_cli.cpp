// The built `contacto` binary, run through std::system: bad input gives exit code 2, a message
// naming the field and no output directory; the flagship solves (exit 0) with outputs that obey
// physical laws and round-trip; `check` accepts them and rejects a tampered forces.csv (6); the
// infeasible example exits 3 with status infeasible and still writes its outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "contacto/io/csv.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "io_test_paths.hpp"
#include "testing/cli.hpp"

namespace {

namespace fs = std::filesystem;
using contacto::testing::examplesDir;
using contacto::testing::readText;
using contacto::testing::TempDir;
using RunResult = contacto::testing::CliResult;

std::string quote(const std::string& s) { return contacto::testing::shellQuote(s); }

/// Runs `contacto <args>` as the unprivileged user (when root) that owns `dir`.
RunResult runCli(const std::string& args, const TempDir& dir) {
  contacto::testing::CliOptions o;
  o.unprivileged_in = &dir;
  return contacto::testing::runCli(args, o);
}

/// The flagship scenario with its relative data paths made absolute, so it can live anywhere.
std::string flagshipAbsolute() {
  std::string text = readText(examplesDir() / "hrp2_double_support.yaml");
  const std::string data = (examplesDir() / ".." / "data").lexically_normal().string() + "/";
  for (std::string::size_type p; (p = text.find("../data/")) != std::string::npos;) text.replace(p, 8, data);
  return text;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not found";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// Solving `scenario_text` must fail with exit 2, an error naming every fragment, and no output.
void expectBadInput(const std::string& scenario_text, const std::vector<std::string>& fragments,
                    const std::string& extra_args = "") {
  TempDir dir("cli_bad");
  const fs::path scenario = dir.path / "bad.yaml", out = dir.path / "out";
  write(scenario, scenario_text);
  const RunResult r = runCli("solve " + quote(scenario.string()) + " --out " + quote(out.string()) + " --quiet " + extra_args,
                             dir);
  EXPECT_EQ(r.code, 2) << r.err;
  for (const auto& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "'" << f << "' not in: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << "an output directory was left behind";
  for (const auto& e : fs::directory_iterator(dir.path))  // nor a temporary one
    EXPECT_EQ(e.path().filename(), "bad.yaml") << e.path();
}

TEST(Cli, BadScenarioFieldsExitTwoWithoutOutput) {
  CONTACTO_REQUIRE_CLI();
  expectBadInput(replaced(flagshipAbsolute(), "mu: 0.7", "mu: -0.3"),
                 {"bad.yaml: contacts.mu: expected a number > 0, got -0.3"});
  expectBadInput(replaced(flagshipAbsolute(), "mu: 0.7", "mu: 0"), {"contacts.mu: expected a number > 0, got 0"});
  expectBadInput(replaced(flagshipAbsolute(), "max_iterations: 500", "max_iteratons: 500"),
                 {"solver.max_iteratons: unknown field"});
  expectBadInput(replaced(flagshipAbsolute(), "taylor_order: 5", "taylor_order: five"),
                 {"constraints.taylor_order: expected an integer in [3, 7], got five"});
  expectBadInput(replaced(flagshipAbsolute(), "  mu: 0.7", "  mu: [0.7"), {"bad.yaml:", "malformed YAML"});
  expectBadInput(replaced(flagshipAbsolute(), "surfaces: [RightFoot, LeftFoot]", "surfaces: [RightFoot, LeftHand]"),
                 {"contacts.surfaces[1]: no surface 'LeftHand'"});
}

TEST(Cli, BadCommandLineExitsTwo) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_args");
  const fs::path scenario = dir.path / "s.yaml";
  write(scenario, flagshipAbsolute());
  expectBadInput(flagshipAbsolute(), {"--formulation: expected one of continuous-min"}, "--formulation bogus");
  expectBadInput(flagshipAbsolute(), {"--mu: expected a number > 0"}, "--mu -1");
  EXPECT_EQ(runCli("solve " + quote(scenario.string()), dir).code, 2);  // --out is required
  EXPECT_EQ(runCli("solve " + quote((dir.path / "missing.yaml").string()) + " --out " + quote((dir.path / "o").string()),
                   dir)
                .code,
            2);
  EXPECT_FALSE(fs::exists(dir.path / "o"));
}

TEST(Cli, UnknownLinkExitsTwo) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_link");
  std::string contacts = readText(contacto::testing::robotFile("hrp2", "contacts.yaml"));
  contacts = replaced(contacts, "link: LLEG_LINK5", "link: LLEG_LINK9");
  write(dir.path / "contacts.yaml", contacts);
  const std::string text = replaced(flagshipAbsolute(), contacto::testing::robotFile("hrp2", "contacts.yaml"),
                                    (dir.path / "contacts.yaml").string());
  expectBadInput(text, {"contacts.file: surface 'LeftFoot' is attached to link 'LLEG_LINK9', which is not a link"});
  std::string single = readText(examplesDir() / "hrp2_single_support.yaml");
  const std::string data = (examplesDir() / ".." / "data").lexically_normal().string() + "/";
  for (std::string::size_type p; (p = single.find("../data/")) != std::string::npos;) single.replace(p, 8, data);
  expectBadInput(replaced(single, "wrist_link: RARM_LINK6", "wrist_link: RARM_LINK66"),
                 {"motion.generated.wrist_link: unknown link 'RARM_LINK66'"});
}

TEST(Cli, CollinearRootPointsExitTwo) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_collinear");
  // Right sole corners all on the line y = 0: J_ff^T loses rank (paper Sec. III).
  std::string contacts = readText(contacto::testing::robotFile("hrp2", "contacts.yaml"));
  contacts = replaced(contacts, "    - [-0.1, -0.075, -0.105]\n    - [0.13, -0.075, -0.105]\n    - [0.13, 0.056, -0.105]\n    - [-0.1, 0.056, -0.105]",
                      "    - [-0.1, 0.0, -0.105]\n    - [0.0, 0.0, -0.105]\n    - [0.05, 0.0, -0.105]\n    - [0.13, 0.0, -0.105]");
  write(dir.path / "contacts.yaml", contacts);
  const std::string text = replaced(flagshipAbsolute(), contacto::testing::robotFile("hrp2", "contacts.yaml"),
                                    (dir.path / "contacts.yaml").string());
  expectBadInput(text, {"bad.yaml: contacts.root:", "collinear"});
}

TEST(Cli, CsvMotionMovingTheRootExitsTwo) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_csv");
  // Half-sitting joints (missing columns take the reference posture) while the base rises by 1 cm:
  // the right sole, the fixed root, would move with it.
  std::string csv = "t,base.x,base.y,base.z,base.qw,base.qx,base.qy,base.qz\n";
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 * i;
    csv += std::to_string(t) + ",0,0," + std::to_string(0.648702 + 0.01 * t) + ",1,0,0,0\n";
  }
  write(dir.path / "moving.csv", csv);
  std::string text = flagshipAbsolute();
  const auto a = text.find("  generated:"), b = text.find("forces:");
  text.replace(a, b - a, "  csv:\n    file: " + (dir.path / "moving.csv").string() + "\n");
  expectBadInput(text, {"motion.csv.file", "moving.csv"});
}

TEST(Cli, FixedIntervalsStraddlingAKnotExitTwo) {
  CONTACTO_REQUIRE_CLI();
  // 20 cubic control points on [0, 2.2]: knots every 2.2/17 s; an interval [0, 1.1] straddles several.
  expectBadInput(replaced(flagshipAbsolute(), "  max_length: 0.2", "  max_length: 2.2\n  boundaries: [0, 1.1, 2.2]"),
                 {"intervals.boundaries[0]: interval [0.000000, 1.100000] straddles the knot"});
}

/// Number of data rows and the header of a CSV file.
contacto::io::CsvTable table(const fs::path& p) { return contacto::io::readCsv(p); }

TEST(Cli, FlagshipSolvesAndCheckAcceptsAndRejectsTampering) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_flagship");
  const fs::path out = dir.path / "hrp2_double_support";
  const RunResult r = runCli("solve " + quote((examplesDir() / "hrp2_double_support.yaml").string()) + " --out " +
                                 quote(out.string()) + " --no-figures",
                             dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("inf_pr"), std::string::npos) << "no progress table on stderr";  // progress shown by default
  const nlohmann::json report = contacto::io::readJson(out / "report.json");
  for (const char* key : {"status", "method", "iterations", "solve_time_s", "setup_time_s", "variables", "constraints",
                          "intervals", "taylor_order", "objective", "contacts", "dense_check"})
    EXPECT_TRUE(report.contains(key)) << key;
  for (const char* key : {"max_fed_residual", "min_normal_force", "min_cone_margin", "max_cone_ratio"})
    EXPECT_TRUE(report["dense_check"].contains(key)) << key;
  EXPECT_EQ(report["status"], "solved");
  EXPECT_EQ(report["method"], "continuous-min");
  EXPECT_EQ(report["variables"], 18 * 20);  // 3k - 6 = 18 components, 20 control points (paper: 360)
  EXPECT_EQ(report["taylor_order"], 5);
  ASSERT_EQ(report["contacts"].size(), 2u);
  const double weight = report["weight_n"].get<double>();
  EXPECT_LE(report["dense_check"]["max_fed_residual"].get<double>(), 1e-9 * weight);
  EXPECT_GE(report["dense_check"]["min_cone_margin"].get<double>(), -1e-6);

  // trajectory.csv / forces.csv: columns, uniform 1 ms times from 0 to T inclusive.
  const auto traj = table(out / "trajectory.csv");
  const auto forces = table(out / "forces.csv");
  ASSERT_EQ(traj.values.rows(), 2201);
  ASSERT_EQ(forces.values.rows(), 2201);
  EXPECT_EQ(traj.columns[0], "t");
  EXPECT_EQ(traj.columns[7], "base.qz");
  EXPECT_EQ(traj.columns.size(), 8u + 30u);  // HRP-2: 30 revolute joints
  EXPECT_EQ(traj.columns[8], "RLEG_JOINT0");
  EXPECT_EQ(forces.columns.size(), 1u + 8u * 9u);
  EXPECT_EQ(forces.columns[1], report["contacts"][0]["name"].get<std::string>() + ".0.px");
  for (Eigen::Index i = 0; i < forces.values.rows(); ++i) ASSERT_NEAR(forces.values(i, 0), 1e-3 * static_cast<double>(i), 1e-12);
  EXPECT_EQ(forces.values(2200, 0), 2.2);
  // Half-sitting at t = 0: the base is where the scenario puts it.
  EXPECT_NEAR(traj.values(0, 3), 0.648702, 1e-6);

  // Physics, independently of the solver and of d_f: Newton's law for the whole robot,
  // sum of contact forces = m (c'' - g), with the CoM c(t) computed from trajectory.csv (the URDF
  // root pose and joints) by forward kinematics and c'' by central differences over 1 ms.
  {
    const contacto::Model model = contacto::Model::fromUrdfFile(contacto::testing::robotFile("hrp2", "hrp2.urdf"));
    contacto::Data<double> data(model);
    std::vector<Eigen::Index> joint_column;
    for (const auto& name : model.jointNames()) joint_column.push_back(traj.find(name));
    auto com = [&](Eigen::Index row) {
      Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
      base.translation() = traj.values.row(row).segment<3>(1).transpose();
      base.linear() = Eigen::Quaterniond(traj.values(row, 4), traj.values(row, 5), traj.values(row, 6), traj.values(row, 7))
                          .normalized()
                          .toRotationMatrix();
      Eigen::VectorXd q(model.nq());
      for (int j = 0; j < model.nq(); ++j) q(j) = traj.values(row, joint_column[static_cast<std::size_t>(j)]);
      const contacto::FixedRoot root(model, model.urdfRootLink(), base);
      contacto::forwardKinematics(model, root, data, q);
      return Eigen::Vector3d(contacto::centerOfMass(model, data));
    };
    const double h = 1e-3, mass = model.totalMass();
    double worst_newton = 0.0;
    for (Eigen::Index row = 1; row < 2200; row += 73) {
      const Eigen::Vector3d acc = (com(row + 1) - 2.0 * com(row) + com(row - 1)) / (h * h);
      Eigen::Vector3d total = Eigen::Vector3d::Zero();
      for (int k = 0; k < 8; ++k) total += forces.values.row(row).segment<3>(1 + 9 * k + 3).transpose();
      const Eigen::Vector3d expected = mass * (acc + Eigen::Vector3d(0, 0, 9.81));
      worst_newton = std::max(worst_newton, (total - expected).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst_newton, 1e-6 * weight) << "sum of forces vs m (c'' - g)";
    EXPECT_NEAR(mass * 9.81, weight, 1e-9 * weight);
  }
  double worst = 0;
  for (Eigen::Index i = 0; i < forces.values.rows(); ++i)
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d f = forces.values.row(i).segment<3>(1 + 9 * k + 3).transpose();
      const Eigen::Vector3d n = forces.values.row(i).segment<3>(1 + 9 * k + 6).transpose();
      const double fn = f.dot(n);
      worst = std::max(worst, (f - fn * n).norm() - 0.7 * fn);
    }
  EXPECT_LE(worst, 1e-6);

  // check: 0 on the untouched output ...
  const RunResult c = runCli("check " + quote(out.string()), dir);
  EXPECT_EQ(c.code, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("max FED residual"), std::string::npos) << c.out;
  // ... 6 once one force in forces.csv is changed by 1 N ...
  {
    auto t = table(out / "forces.csv");
    t.values(1000, 6) += 1.0;  // first point's fz at t = 1 s
    std::ofstream f(out / "forces.csv", std::ios::binary | std::ios::trunc);
    contacto::io::writeCsv(f, t);
  }
  const RunResult bad = runCli("check " + quote(out.string()), dir);
  EXPECT_EQ(bad.code, 6) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("forces.csv forces"), std::string::npos) << bad.out;
  // ... and 2 when a file is missing.
  fs::remove(out / "solution.json");
  const RunResult missing = runCli("check " + quote(out.string()), dir);
  EXPECT_EQ(missing.code, 2) << missing.out << missing.err;
  EXPECT_NE(missing.err.find("solution.json"), std::string::npos) << missing.err;
}

TEST(Cli, InfeasibleExampleExitsThreeAndStillWritesOutputs) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_infeasible");
  const fs::path out = dir.path / "inf";
  const RunResult r = runCli("solve " + quote((examplesDir() / "hrp2_sway_infeasible.yaml").string()) + " --out " +
                                 quote(out.string()) + " --quiet",
                             dir);
  ASSERT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_TRUE(r.err.empty() || r.err.find("iter") == std::string::npos) << "--quiet printed progress: " << r.err;
  const nlohmann::json report = contacto::io::readJson(out / "report.json");
  EXPECT_EQ(report["status"], "infeasible");
  EXPECT_FALSE(report["dense_check"]["passed"].get<bool>());
  EXPECT_TRUE(fs::exists(out / "forces.csv"));
  // check reports the violation.
  EXPECT_EQ(runCli("check " + quote(out.string()), dir).code, 6);
}

}  // namespace

namespace {

TEST(Cli, CsvMotionScenarioSolvesAndChecks) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_csvmotion");
  const fs::path out = dir.path / "csv";
  const RunResult r = runCli("solve " + quote((examplesDir() / "hrp2_double_support_csv.yaml").string()) + " --out " +
                                 quote(out.string()) + " --quiet --no-figures",
                             dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json report = contacto::io::readJson(out / "report.json");
  EXPECT_EQ(report["motion"]["source"], "csv");
  EXPECT_EQ(report["figures"]["made"], false);
  EXPECT_NE(report["figures"]["note"].get<std::string>().find("disabled"), std::string::npos);
  const RunResult c = runCli("check " + quote(out.string()), dir);
  EXPECT_EQ(c.code, 0) << c.out << c.err;
}

}  // namespace

namespace {

TEST(Cli, OverridesAreRecordedAndRecheckedAndBadRunsKeepAnOldOutput) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("cli_overrides");
  const fs::path out = dir.path / "hull";
  const RunResult r = runCli("solve " + quote((examplesDir() / "hrp2_double_support.yaml").string()) + " --out " +
                                 quote(out.string()) + " --quiet --no-figures --formulation hull --mu 0.5",
                             dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json report = contacto::io::readJson(out / "report.json");
  EXPECT_EQ(report["method"], "hull");
  EXPECT_EQ(report["overrides"]["formulation"], "hull");
  EXPECT_EQ(report["overrides"]["mu"], 0.5);
  for (const auto& c : report["contacts"]) EXPECT_EQ(c["mu"], 0.5);
  // check rebuilds the same (overridden) problem: with the scenario's mu = 0.7 the cone margins
  // recomputed from forces.csv would differ from report.json's.
  const RunResult c = runCli("check " + quote(out.string()), dir);
  EXPECT_EQ(c.code, 0) << c.out << c.err;

  // A failing run (bad input) into the same directory leaves the previous, complete output alone.
  const std::string before = readText(out / "forces.csv");
  const RunResult bad = runCli("solve " + quote((examplesDir() / "hrp2_double_support.yaml").string()) + " --out " +
                                   quote(out.string()) + " --quiet --mu -2",
                               dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(readText(out / "forces.csv"), before);
  EXPECT_EQ(runCli("check " + quote(out.string()), dir).code, 0);
}

}  // namespace
