// The shared reader of `contacto solve` output folders (solution_folder.hpp), used by check,
// certify and the trajectory checks: a solved flagship (the built CLI, as the unprivileged user,
// in a temporary folder) read back has every file, its rebuilt motion reproduces trajectory.csv's
// joints at the files' times, torques.csv is read when (and only when) it is there, and a missing
// or malformed file is an InputError naming it.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "contacto/core/error.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/solution_folder.hpp"
#include "io_test_paths.hpp"
#include "testing/cli.hpp"

namespace {

namespace fs = std::filesystem;
using contacto::testing::readText;
using contacto::testing::TempDir;
using contacto::testing::writeText;

/// The flagship at 100 Hz with absolute data paths.
std::string flagship100Hz() {
  std::string text = readText(contacto::testing::examplesDir() / "hrp2_double_support.yaml");
  const std::string data = (contacto::testing::examplesDir() / ".." / "data").lexically_normal().string() + "/";
  for (std::string::size_type p; (p = text.find("../data/")) != std::string::npos;) text.replace(p, 8, data);
  const auto rate = text.find("rate: 1000");
  if (rate != std::string::npos) text.replace(rate, 10, "rate: 100");
  return text;
}

std::string loadError(const fs::path& dir) {
  try {
    (void)contacto::io::loadSolutionFolder(dir);
  } catch (const contacto::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SolutionFolder, ReadsEveryFileAndRebuildsTheMotionTorquesWhenPresent) {
  CONTACTO_REQUIRE_CLI();
  TempDir dir("solution_folder");
  writeText(dir.path / "s.yaml", flagship100Hz());
  contacto::testing::CliOptions o;
  o.unprivileged_in = &dir;
  const fs::path out = dir.path / "out";
  const auto solve = contacto::testing::runCli("solve " + contacto::testing::shellQuote((dir.path / "s.yaml").string()) +
                                                   " --quiet --no-figures --out " + contacto::testing::shellQuote(out.string()),
                                               o);
  ASSERT_EQ(solve.code, 0) << solve.all();

  const contacto::io::SolutionFolder f = contacto::io::loadSolutionFolder(out);
  const nlohmann::json report = nlohmann::json::parse(readText(out / "report.json"));
  EXPECT_EQ(f.status, report["status"].get<std::string>());
  EXPECT_EQ(f.scenario.name, "hrp2_double_support");
  EXPECT_EQ(static_cast<int>(f.intervals.size()), report["intervals"].get<int>());
  EXPECT_FALSE(f.torques.has_value());  // a force-only scenario writes none
  const double duration = f.input.motion.t1() - f.input.motion.t0();
  EXPECT_EQ(f.forces.values.rows(), static_cast<Eigen::Index>(duration * 100.0 + 1.5));
  EXPECT_EQ(f.trajectory.values.rows(), f.forces.values.rows());
  EXPECT_EQ(f.surface_forces.values.rows(), f.forces.values.rows());
  // The rebuilt motion against the file's joints (columns 8.. are the joints, Model order).
  const auto& names = f.input.model->jointNames();
  ASSERT_EQ(f.trajectory.values.cols(), static_cast<Eigen::Index>(8 + names.size()));
  double worst = 0.0;
  for (Eigen::Index r = 0; r < f.trajectory.values.rows(); r += 7) {
    const Eigen::VectorXd q = f.input.motion.evaluate(f.trajectory.values(r, 0));
    worst = std::max(worst, (f.trajectory.values.row(r).tail(q.size()).transpose() - q).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-12);

  // torques.csv present: read as a table; malformed: named.
  const fs::path copy = dir.path / "copy";
  fs::copy(out, copy);
  writeText(copy / "torques.csv", "t,a,b\n0,1,2\n0.5,3,4\n");
  const contacto::io::SolutionFolder g = contacto::io::loadSolutionFolder(copy);
  ASSERT_TRUE(g.torques.has_value());
  EXPECT_EQ(g.torques->columns.size(), 3u);
  EXPECT_EQ(g.torques->values(1, 2), 4.0);
  writeText(copy / "torques.csv", "");
  EXPECT_NE(loadError(copy).find("torques.csv"), std::string::npos) << loadError(copy);
  fs::remove(copy / "torques.csv");
  fs::remove(copy / "forces.csv");
  EXPECT_NE(loadError(copy).find("forces.csv"), std::string::npos) << loadError(copy);
  EXPECT_NE(loadError(dir.path / "missing").find("not a directory"), std::string::npos);
}

}  // namespace
