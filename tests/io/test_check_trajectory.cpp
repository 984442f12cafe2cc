// The trajectory part of `contacto check` (io/check_trajectory.hpp) and the trajectory figures
// (scripts/plot_trajectory.py, io/trajectory_figures.hpp):
//  - the URDF-tree inverse dynamics the check uses agrees with the solver's re-rooted backward pass
//    (model/joint_torques.hpp), two independent routes, on HRP-2 and JVRC-1 (mimic fingers) at
//    random states with Newton–Euler-consistent forces, and its root rows vanish;
//  - one real `contacto solve examples/hrp2_squat_reach_trajopt.yaml` (the squat with a pose goal
//    and a reference cost; shared by the tests below): check passes with every trajectory row; a
//    tampered torques.csv, a motion whose held foot moves and a pose goal the motion does not reach
//    are reported with a clear failure line (exit 6); a missing torques.csv is bad input (exit 2);
//  - the figures exist, are PNGs, and have the expected panels; the script on a synthetic folder.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/io/check_trajectory.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/figures.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/joint_torques.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/posture.hpp"
#include "io_test_paths.hpp"
#include "testing/cli.hpp"

namespace {

namespace fs = std::filesystem;
using namespace contacto;
using contacto::testing::TempDir;

// ---- the inverse dynamics against jointTorques ----

void compareInverseDynamics(const std::string& name, const std::string& root_link) {
  const Model model = Model::fromUrdfFile(contacto::testing::robotFile(name, name + ".urdf"));
  ContactSetOptions o;
  o.mu = 0.7;
  o.root = "RightFoot";
  const ContactSet contacts = loadContactSet(contacto::testing::robotFile(name, "contacts.yaml"), o);
  const Eigen::VectorXd q0 = loadPosture(model, contacto::testing::robotFile(name, "halfsitting.yaml"));
  const FixedRoot root(model, root_link, Eigen::Isometry3d::Identity());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Data<double> d(model);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(model.nq()), qd(model.nq()), qdd(model.nq());
    for (int c = 0; c < model.nq(); ++c) q[c] = q0[c] + 0.2 * u(rng), qd[c] = u(rng), qdd[c] = 3.0 * u(rng);
    const Vector6<double> df = newtonEulerWrench(model, root, d, q, qd, qdd);
    // Every contact point gets an arbitrary force, except three root points whose forces make
    // sum_k [f_k; p_k x f_k] = d_f exactly (a 6 x 9 system of full rank).
    std::vector<LinkPoint> points;
    std::vector<std::size_t> bodies;
    std::vector<bool> isRoot;
    for (Eigen::Index s = 0; s < contacts.surfaceCount(); ++s)
      for (Eigen::Index i = 0; i < contacts.surface(s).pointCount(); ++i) {
        points.push_back(model.linkPoint(contacts.surface(s).link, contacts.surface(s).points.col(i)));
        bodies.push_back(model.links()[points.back().link].body);
        isRoot.push_back(s == contacts.rootIndex() && i < 3);
      }
    const Eigen::Index k = static_cast<Eigen::Index>(points.size());
    Eigen::Matrix3Xd P(3, k), F(3, k);
    Vector6<double> rest = df;
    Eigen::MatrixXd A(6, 9);
    int a = 0;
    for (Eigen::Index j = 0; j < k; ++j) {
      P.col(j) = pointPosition(model, d, points[static_cast<std::size_t>(j)]);
      if (isRoot[static_cast<std::size_t>(j)]) {
        A.block<3, 3>(0, 3 * a).setIdentity();
        Eigen::Matrix3d S;
        S << 0, -P(2, j), P(1, j), P(2, j), 0, -P(0, j), -P(1, j), P(0, j), 0;
        A.block<3, 3>(3, 3 * a) = S;
        ++a;
        continue;
      }
      F.col(j) = 100.0 * Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng));
      rest.head<3>() -= F.col(j);
      rest.tail<3>() -= P.col(j).cross(F.col(j));
    }
    ASSERT_EQ(a, 3);
    const Eigen::VectorXd x = A.completeOrthogonalDecomposition().solve(Eigen::VectorXd(rest));
    a = 0;
    for (Eigen::Index j = 0; j < k; ++j)
      if (isRoot[static_cast<std::size_t>(j)]) F.col(j) = x.segment<3>(3 * a++);
    Eigen::VectorXd tauSolver(model.nq()), tauUrdf;
    Vector6<double> solverResidual;
    forwardKinematics(model, root, d, q, qd, qdd);
    jointTorques(model, root, d, points, F, tauSolver, &solverResidual);
    Eigen::Matrix<double, 6, 1> urdfResidual;
    io::urdfInverseDynamics(model, root, q, qd, qdd, P, F, bodies, tauUrdf, &urdfResidual);
    const double scale = std::max(1.0, tauSolver.cwiseAbs().maxCoeff());
    std::printf("[ %s ] trial %d: max |tau| %.3g N m, max difference %.3g, root residuals %.3g / %.3g\n", name.c_str(),
                trial, tauSolver.cwiseAbs().maxCoeff(), (tauUrdf - tauSolver).cwiseAbs().maxCoeff(),
                solverResidual.cwiseAbs().maxCoeff(), urdfResidual.cwiseAbs().maxCoeff());
    EXPECT_LT((tauUrdf - tauSolver).cwiseAbs().maxCoeff(), 1e-9 * scale) << name;
    EXPECT_LT(urdfResidual.cwiseAbs().maxCoeff(), 1e-8 * scale) << name;
    EXPECT_LT(solverResidual.cwiseAbs().maxCoeff(), 1e-8 * scale) << name;
  }
}

TEST(CheckTrajectory, UrdfInverseDynamicsAgreesWithTheSolversTorques) {
  compareInverseDynamics("hrp2", "RLEG_LINK5");
  compareInverseDynamics("jvrc1", "R_ANKLE_P_S");
}

// ---- one real run of the shipped example ----

std::string quote(const std::string& s) { return contacto::testing::shellQuote(s); }

class TrajectoryOutputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!contacto::testing::cliAvailable()) return;
    dir_ = new TempDir("trajout");
    dir_->handToUnprivilegedUser();
    contacto::testing::CliOptions o;
    o.unprivileged_in = dir_;
    const auto start = std::chrono::steady_clock::now();
    solve_ = new contacto::testing::CliResult(contacto::testing::runCli(
        "solve " + quote((contacto::testing::examplesDir() / "hrp2_squat_reach_trajopt.yaml").string()) + " --out " +
            quote((dir_->path / "out").string()) + " --quiet",
        o));
    solve_wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  static void TearDownTestSuite() {
    delete solve_;
    delete dir_;
    solve_ = nullptr;
    dir_ = nullptr;
  }
  void SetUp() override {
    CONTACTO_REQUIRE_CLI();
    ASSERT_EQ(solve_->code, 0) << solve_->all();
  }
  static fs::path out() { return dir_->path / "out"; }
  /// A copy of the output folder for tampering (the original stays as solved).
  static fs::path copy(const std::string& name) {
    const fs::path to = dir_->path / name;
    fs::copy(out(), to, fs::copy_options::recursive);
    dir_->handToUnprivilegedUser();
    return to;
  }
  static contacto::testing::CliResult check(const fs::path& d) {
    contacto::testing::CliOptions o;
    o.unprivileged_in = dir_;
    return contacto::testing::runCli("check " + quote(d.string()), o);
  }
  static inline TempDir* dir_ = nullptr;
  static inline contacto::testing::CliResult* solve_ = nullptr;
  static inline double solve_wall_s_ = 0.0;  // the whole `contacto solve` process, wall clock
};

bool isPng(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && sig[1] == 'P' && sig[2] == 'N' && sig[3] == 'G';
}

/// The verdict of a row of the check table ("ok" or the failure), "" if the row is absent.
std::string verdictOf(const std::string& table, const std::string& quantity) {
  const auto p = table.find("\n" + quantity);
  if (p == std::string::npos) return "";
  const auto end = table.find('\n', p + 1);
  return table.substr(p + 1, end - p - 1);
}

TEST_F(TrajectoryOutputs, CheckRecomputesEveryTrajectoryQuantityAndPasses) {
  const auto c = check(out());
  std::printf("%s\n", c.out.c_str());
  EXPECT_EQ(c.code, 0) << c.all();
  for (const char* row : {"torques.csv vs URDF inverse dynamics [N m]", "inverse dynamics root residual [N, N m]",
                          "max torque ratio |tau| / limit", "max joint limit violation [rad]",
                          "max velocity ratio |q'| / limit", "max contact drift [m]", "CoM goal error [m]",
                          "com.csv vs forward kinematics [m]", "report.json dense_check.trajectory_passed",
                          "duration vs the scenario's (fixed) [s]", "pose goal 0 (LARM_LINK6) position error [m]",
                          "report.json dense_check.pose_goals_passed", "drift of every surface point (CSV) [m]"}) {
    const std::string line = verdictOf(c.out, row);
    EXPECT_FALSE(line.empty()) << "no row '" << row << "'";
    EXPECT_TRUE(line.find(" ok") != std::string::npos || line.find(" info:") != std::string::npos) << line;
  }
}

// report.json's CPU times of an optimized motion are the solving thread's (they were left at 0):
// positive, and together within the wall time of the whole process (one thread's CPU time cannot
// exceed it).
TEST_F(TrajectoryOutputs, ReportCarriesTheSolvingThreadsCpuTimes) {
  const nlohmann::json report = io::readJson(out() / "report.json");
  const double setup = report.at("setup_cpu_time_s").get<double>(), solve = report.at("solve_cpu_time_s").get<double>();
  std::printf("setup %.3f s CPU, solve %.3f s CPU, process %.3f s wall\n", setup, solve, solve_wall_s_);
  EXPECT_GT(setup, 0.0);
  EXPECT_GT(solve, 0.0);
  EXPECT_LE(setup + solve, solve_wall_s_);
}

TEST_F(TrajectoryOutputs, TamperedTorquesAreReported) {
  const fs::path d = copy("tampered_torques");
  io::CsvTable t = io::readCsv(d / "torques.csv");
  t.values(t.values.rows() / 2, t.find("LLEG_JOINT3")) += 0.01;  // 0.01 N m
  {
    std::ofstream f(d / "torques.csv");
    io::writeCsv(f, t);
  }
  const auto c = check(d);
  EXPECT_EQ(c.code, 6) << c.all();
  EXPECT_NE(c.out.find("torques.csv vs URDF inverse dynamics [N m]: differs from the recomputation by 0.01"),
            std::string::npos)
      << c.out;
}

TEST_F(TrajectoryOutputs, AHeldFootThatMovesIsReported) {
  // The left hip roll's middle control points turned by 0.01 rad in solution.json's motion: the
  // held left sole moves by millimetres, beyond the 0.1 mm bound.
  const fs::path d = copy("moved_foot");
  nlohmann::json sol = io::readJson(d / "solution.json");
  const auto names = sol["joint_names"].get<std::vector<std::string>>();
  const std::size_t j = static_cast<std::size_t>(std::find(names.begin(), names.end(), "LLEG_JOINT1") - names.begin());
  ASSERT_LT(j, names.size());
  auto& cps = sol["motion_spline"]["control_points"];
  for (std::size_t i = 5; i + 5 < cps.size(); ++i) cps[i][j] = cps[i][j].get<double>() + 0.01;
  io::writeJson(d / "solution.json", sol);
  const auto c = check(d);
  EXPECT_EQ(c.code, 6) << c.all();
  const std::string line = verdictOf(c.out, "max contact drift [m]");
  EXPECT_NE(line.find("violates the limit"), std::string::npos) << c.out;
}

TEST_F(TrajectoryOutputs, APoseGoalTheMotionMissesIsReported) {
  // The goal moved by 1 cm in the scenario solution.json embeds (what check rebuilds from).
  const fs::path d = copy("moved_goal");
  nlohmann::json sol = io::readJson(d / "solution.json");
  std::string yaml = sol["scenario_yaml"].get<std::string>();
  const std::string from = "offset: [0.10, 0.0, 0.05]";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), "offset: [0.11, 0.0, 0.05]");
  sol["scenario_yaml"] = yaml;
  io::writeJson(d / "solution.json", sol);
  const auto c = check(d);
  EXPECT_EQ(c.code, 6) << c.all();
  const std::string line = verdictOf(c.out, "pose goal 0 (LARM_LINK6) position error [m]");
  EXPECT_NE(line.find("violates the tolerance"), std::string::npos) << c.out;
}

TEST_F(TrajectoryOutputs, MissingTorquesFileIsBadInput) {
  const fs::path d = copy("no_torques");
  fs::remove(d / "torques.csv");
  const auto c = check(d);
  EXPECT_EQ(c.code, 2) << c.all();
  EXPECT_NE(c.err.find("torques.csv"), std::string::npos) << c.err;
}

TEST_F(TrajectoryOutputs, FiguresOfTheOptimizedMotionAreWritten) {
  const nlohmann::json report = io::readJson(out() / "report.json");
  const auto files = report["figures"]["files"].get<std::vector<std::string>>();
  EXPECT_TRUE(report["figures"]["made"].get<bool>()) << report["figures"].dump();
  for (const char* f : {"cone_ratio.png", "contact_forces.png", "torque_ratio.png", "com_drift.png"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
    EXPECT_TRUE(isPng(out() / f)) << f;
    EXPECT_GT(fs::file_size(out() / f), 10000u) << f;
  }
  // The panels: the script says what it drew (run again on the folder, with a log).
  const fs::path d = copy("figures_again");
  const fs::path log = dir_->path / "plot.log";
  const io::FigureResult r = io::makeFigures(contacto::testing::scriptsDir() / "plot_trajectory.py", d, log,
                                             {"torque_ratio.png", "com_drift.png"});
  ASSERT_TRUE(r.made) << r.note;
  const std::string text = contacto::testing::readText(log);
  EXPECT_NE(text.find("torque_ratio.png: 2 panels (per joint, max over joints)"), std::string::npos) << text;
  EXPECT_NE(text.find("com_drift.png: 2 panels (CoM, LeftFoot drift)"), std::string::npos) << text;
}

}  // namespace
