// `contacto batch`, run through the built CLI (as the unprivileged user when root): each run in its
// own process, its exit code in the table and in summary/summary.json whatever the others do (a bad
// file, an infeasible motion, a process killed by the CPU limit); the runs' folders are solve's
// own; every destination is checked before anything runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "contacto/core/output_folder.hpp"
#include "testing/cli.hpp"
#include "testing/data.hpp"
#include "testing/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
namespace ct = contacto::testing;

std::string example(const std::string& name) {
  return ct::shellQuote((fs::path(ct::dataDir()).parent_path() / "examples" / (name + ".yaml")).string());
}

ct::CliResult batch(const ct::TempDir& dir, const std::string& args) {
  ct::CliOptions options;
  options.unprivileged_in = &dir;
  return ct::runCli("batch " + args, options);
}

std::map<std::string, nlohmann::json> summaryByName(const fs::path& summary_json) {
  std::map<std::string, nlohmann::json> m;
  for (const auto& r : nlohmann::json::parse(ct::readText(summary_json))) m[r.at("name").get<std::string>()] = r;
  return m;
}

TEST(Batch, EachRunKeepsItsOwnExitCode) {
  CONTACTO_REQUIRE_CLI();
  ct::TempDir dir("batch_mixed");
  ct::writeText(dir / "broken.yaml", "robot: [\n");
  const fs::path out = dir / "out";
  const auto r = batch(dir, example("hrp2_double_support") + " " + example("hrp2_sway_infeasible") + " " +
                                ct::shellQuote((dir / "broken.yaml").string()) + " --out " + ct::shellQuote(out.string()) +
                                " --jobs 2 --no-figures");
  EXPECT_EQ(r.code, 7) << r.all();  // some runs failed
  auto s = summaryByName(out / "summary" / "summary.json");
  ASSERT_EQ(s.size(), 3u) << r.all();
  EXPECT_EQ(s["hrp2_double_support"].at("exit_code"), 0);
  EXPECT_EQ(s["hrp2_double_support"].at("status"), "solved");
  EXPECT_EQ(s["hrp2_sway_infeasible"].at("exit_code"), 3);
  EXPECT_EQ(s["hrp2_sway_infeasible"].at("status"), "infeasible");
  EXPECT_EQ(s["broken"].at("exit_code"), 2);
  // The runs' folders are solve's (infeasible runs still write theirs); the bad one has none, its
  // message is in its log.
  EXPECT_TRUE(fs::is_regular_file(out / "hrp2_double_support" / "report.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "hrp2_sway_infeasible" / "report.json"));
  EXPECT_FALSE(fs::exists(out / "broken"));
  EXPECT_NE(ct::readText(out / "summary" / "broken.log").find("broken.yaml:2"), std::string::npos);
  // The table names every run with its exit code and meaning.
  EXPECT_NE(r.out.find("hrp2_sway_infeasible  3     infeasible"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bad input"), std::string::npos) << r.out;
  // Nothing of ours left but the runs and the summary.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    ++entries;
    EXPECT_NE(e.path().filename().string().rfind(".contacto-batch-logs", 0), 0u) << "log folder left: " << e.path();
  }
  EXPECT_EQ(entries, 3);
  // The same batch again replaces its own folders.
  const auto again = batch(dir, example("hrp2_double_support") + " --out " + ct::shellQuote(out.string()) + " --no-figures --quiet");
  EXPECT_EQ(again.code, 0) << again.all();
  EXPECT_EQ(summaryByName(out / "summary" / "summary.json").size(), 1u);
  EXPECT_TRUE(fs::is_regular_file(out / "hrp2_sway_infeasible" / "report.json")) << "another batch's run is not ours to remove";
}

TEST(Batch, AKilledRunIsReportedAndTheOthersFinish) {
  CONTACTO_REQUIRE_CLI();
  ct::TempDir dir("batch_killed");
  const fs::path out = dir / "out";
  // 1 s of CPU per process: the 4 s sway with the hull formulation (IPOPT on the direct rows, several
  // seconds of CPU) is killed, the flagship (0.3 s with hull) is not.
  ct::CliOptions options;
  options.unprivileged_in = &dir;
  options.cpu_limit_s = 1;
  const ct::CliResult r = ct::runCli("batch " + example("hrp2_sway") + " " + example("hrp2_double_support") + " --out " +
                                         ct::shellQuote(out.string()) + " --formulation hull --no-figures --quiet --jobs 2",
                                     options);
  EXPECT_EQ(r.code, 7) << r.all();
  auto s = summaryByName(out / "summary" / "summary.json");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s["hrp2_double_support"].at("exit_code"), 0);
  const int signal = s["hrp2_sway"].at("signal").get<int>();
  EXPECT_TRUE(signal == SIGXCPU || signal == SIGKILL) << signal;
  EXPECT_EQ(s["hrp2_sway"].at("exit_code"), 128 + signal);
  EXPECT_FALSE(fs::exists(out / "hrp2_sway")) << "a killed solve leaves no output folder";
  EXPECT_NE(r.all().find("killed by signal"), std::string::npos) << r.all();
}

TEST(Batch, DestinationsAreCheckedBeforeAnythingRuns) {
  CONTACTO_REQUIRE_CLI();
  ct::TempDir dir("batch_refused");
  const fs::path out = dir / "out";
  // Two scenarios with the same file name would write the same folder.
  fs::create_directory(dir / "a");
  fs::copy_file(fs::path(ct::dataDir()).parent_path() / "examples" / "hrp2_double_support.yaml", dir / "a" / "hrp2_double_support.yaml");
  auto r = batch(dir, example("hrp2_double_support") + " " + ct::shellQuote((dir / "a" / "hrp2_double_support.yaml").string()) +
                          " --out " + ct::shellQuote(out.string()));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("would both write"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A run's folder holding the user's files: refused up front, nothing solved, nothing touched.
  fs::create_directories(out / "hrp2_double_support");
  ct::writeText(out / "hrp2_double_support" / "mine.txt", "keep me");
  r = batch(dir, example("hrp2_sway") + " " + example("hrp2_double_support") + " --out " + ct::shellQuote(out.string()));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("choose a new folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "hrp2_sway"));
  EXPECT_FALSE(fs::exists(out / "summary"));
  EXPECT_EQ(ct::readText(out / "hrp2_double_support" / "mine.txt"), "keep me");
  // Reserved name, bad --jobs.
  ct::writeText(dir / "summary.yaml", "x: 1\n");
  r = batch(dir, ct::shellQuote((dir / "summary.yaml").string()) + " --out " + ct::shellQuote((dir / "o2").string()));
  EXPECT_EQ(r.code, 2) << r.all();
  r = batch(dir, example("hrp2_double_support") + " --out " + ct::shellQuote((dir / "o3").string()) + " --jobs 0");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_FALSE(fs::exists(dir / "o2"));
  EXPECT_FALSE(fs::exists(dir / "o3"));
}

}  // namespace
