// `--out` never deletes what contacto did not write (README.md, "Output folders"). Each case runs
// the built CLI in its own temporary folder, as the unprivileged user when the tests are root, and
// asserts that the user's sentinel files survive, byte for byte, and that refusals (exit 2, the
// reason, "choose a new folder, or delete it yourself") come before any work and change nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/core/output_folder.hpp"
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

constexpr const char* kWhatToDo = "choose a new folder, or delete it yourself";

/// Every file and folder under `root` (relative path -> content, "<dir>" for folders).
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string rel = fs::relative(e.path(), root).string();
    if (e.is_symlink())
      s[rel] = "<link " + fs::read_symlink(e.path()).string() + ">";
    else
      s[rel] = e.is_directory() ? "<dir>" : readText(e.path());
  }
  return s;
}

/// The flagship scenario (about a second to solve) with absolute data paths, written into `dir`.
fs::path flagshipIn(const fs::path& dir) {
  std::string text = readText(contacto::testing::examplesDir() / "hrp2_double_support.yaml");
  const std::string data = contacto::testing::sourceRoot().string() + "/data/";
  for (std::string::size_type p; (p = text.find("../data/")) != std::string::npos;) text.replace(p, 8, data);
  fs::create_directories(dir);
  writeText(dir / "s.yaml", text);
  return dir / "s.yaml";
}

struct Fixture {
  TempDir tmp{"out_rules"};
  fs::path scenario = flagshipIn(tmp / "scenario");

  CliResult solve(const fs::path& out, const std::string& extra = "", const fs::path& cwd = {}) const {
    CliOptions o;
    o.unprivileged_in = &tmp;
    o.cwd = cwd;
    return contacto::testing::runCli(
        "solve " + shellQuote(scenario.string()) + " --out " + shellQuote(out.string()) + " --quiet --no-figures " + extra,
        o);
  }
  CliResult run(const std::string& args, const fs::path& cwd = {}, const std::string& env = "") const {
    CliOptions o;
    o.unprivileged_in = &tmp;
    o.cwd = cwd;
    o.env = env;
    return contacto::testing::runCli(args, o);
  }
};

/// A refusal: exit 2, the reason and the advice in the message, nothing under the temp folder changed.
void expectRefused(const Fixture& f, const CliResult& r, const std::map<std::string, std::string>& before,
                   const std::string& reason) {
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find(reason), std::string::npos) << "'" << reason << "' not in: " << r.err;
  EXPECT_NE(r.err.find(kWhatToDo), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("building the problem"), std::string::npos) << "refused after work started: " << r.err;
  EXPECT_EQ(snapshot(f.tmp.path), before) << "the refused run changed files";
}

TEST(OutputFolders, NewFolderWithMissingParentsIsWrittenWithItsMarker) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  const fs::path out = f.tmp / "a/b/out";
  const CliResult r = f.solve(out);
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string marker = readText(out / contacto::kOutputMarkerName);
  EXPECT_EQ(marker.rfind("contacto-output 1\n", 0), 0u) << marker;
  for (const char* name : {"report.json", "solution.json", "trajectory.csv", "forces.csv", "surface_forces.csv",
                           "scenario.yaml"}) {
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
    EXPECT_NE(marker.find(std::string("\nfile ") + name + "\n"), std::string::npos) << name << " not in the marker";
  }
  // Nothing else beside it: the new folder's temporary sibling is gone.
  EXPECT_EQ(std::distance(fs::directory_iterator(f.tmp / "a/b"), fs::directory_iterator()), 1);
  // Readable by others like any folder mkdir makes (mkdtemp alone would give 0700).
  EXPECT_NE(fs::status(out).permissions() & fs::perms::others_read, fs::perms::none);
}

TEST(OutputFolders, EmptyFolderIsWritten) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  fs::create_directories(f.tmp / "empty");
  writeText(f.tmp / "sentinel.txt", "mine");
  const CliResult r = f.solve(f.tmp / "empty");
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(fs::is_regular_file(f.tmp / "empty/report.json"));
  EXPECT_EQ(readText(f.tmp / "sentinel.txt"), "mine");
}

TEST(OutputFolders, PreviousOutputIsReplacedAndItsSiblingsSurvive) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  const fs::path out = f.tmp / "out";
  ASSERT_EQ(f.solve(out).code, 0);
  // Siblings of the user's, including names the old implementation used for its temporary.
  fs::create_directories(f.tmp / "out.tmp-1");
  writeText(f.tmp / "out.tmp-1/sentinel.txt", "mine");
  writeText(f.tmp / ".out.contacto-new-AAAAAA", "mine too");
  const auto siblings_before = snapshot(f.tmp / "out.tmp-1");
  const std::string first = readText(out / "report.json");
  const CliResult r = f.solve(out, "--mu 0.5");
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string second = readText(out / "report.json");
  EXPECT_NE(first, second) << "not replaced";
  EXPECT_NE(second.find("\"mu\": 0.5"), std::string::npos);
  EXPECT_EQ(snapshot(f.tmp / "out.tmp-1"), siblings_before);
  EXPECT_EQ(readText(f.tmp / ".out.contacto-new-AAAAAA"), "mine too");
  // Nothing left over: scenario/, out/, and the two sentinels.
  EXPECT_EQ(std::distance(fs::directory_iterator(f.tmp.path), fs::directory_iterator()), 4);
}

TEST(OutputFolders, PreviousOutputHoldingAFileOfTheUsersIsRefused) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  const fs::path out = f.tmp / "out";
  ASSERT_EQ(f.solve(out).code, 0);
  writeText(out / "notes.txt", "my notes");
  const auto before = snapshot(f.tmp.path);
  expectRefused(f, f.solve(out), before, "holds 'notes.txt', which contacto did not write");
  // A folder of the user's inside it, too.
  fs::remove(out / "notes.txt");
  fs::create_directories(out / "mine");
  writeText(out / "mine/sentinel.txt", "mine");
  const auto before2 = snapshot(f.tmp.path);
  expectRefused(f, f.solve(out), before2, "holds 'mine', which contacto did not write");
}

TEST(OutputFolders, NonEmptyFolderWithoutMarkerIsRefused) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  fs::create_directories(f.tmp / "work");
  writeText(f.tmp / "work/thesis.tex", "years of work");
  const auto before = snapshot(f.tmp.path);
  expectRefused(f, f.solve(f.tmp / "work"), before, "is a folder that contacto did not write");
  // A marker that is not contacto's (any other content) does not make it contacto's.
  writeText(f.tmp / "work" / contacto::kOutputMarkerName, "hello\n");
  const auto before2 = snapshot(f.tmp.path);
  expectRefused(f, f.solve(f.tmp / "work"), before2, "marker that contacto cannot read");
}

TEST(OutputFolders, FileIsRefused) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  writeText(f.tmp / "results", "a file of the user's");
  const auto before = snapshot(f.tmp.path);
  expectRefused(f, f.solve(f.tmp / "results"), before, "exists and is not a folder");
}

TEST(OutputFolders, SymbolicLinkIsRefused) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  fs::create_directories(f.tmp / "real");
  writeText(f.tmp / "real/sentinel.txt", "mine");
  fs::create_directory_symlink(f.tmp / "real", f.tmp / "link");
  fs::create_directories(f.tmp / "empty");
  fs::create_directory_symlink(f.tmp / "empty", f.tmp / "link_to_empty");
  const auto before = snapshot(f.tmp.path);
  expectRefused(f, f.solve(f.tmp / "link"), before, "is a symbolic link");
  expectRefused(f, f.solve(f.tmp / "link_to_empty"), before, "is a symbolic link");
}

TEST(OutputFolders, CurrentFolderAndItsAncestorsAreRefused) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  fs::create_directories(f.tmp / "a/b/c");
  const auto before = snapshot(f.tmp.path);
  expectRefused(f, f.solve(".", "", f.tmp / "a/b/c"), before, "is the current folder");
  expectRefused(f, f.solve(f.tmp / "a/b/c", "", f.tmp / "a/b/c"), before, "is the current folder");
  expectRefused(f, f.solve("..", "", f.tmp / "a/b/c"), before, "is an ancestor of the current folder");
  expectRefused(f, f.solve(f.tmp / "a", "", f.tmp / "a/b/c"), before, "is an ancestor of the current folder");
  // "c/." and "c/" name the same folder.
  expectRefused(f, f.solve(f.tmp / "a/b/c/.", "", f.tmp / "a/b/c"), before, "is the current folder");
}

TEST(OutputFolders, HomeFolderAndItsAncestorsAreRefused) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  // HOME points into the temp folder: the real home is never named.
  fs::create_directories(f.tmp / "users/me");
  writeText(f.tmp / "users/me/.profile", "mine");
  const auto before = snapshot(f.tmp.path);
  const std::string home = "HOME=" + shellQuote((f.tmp / "users/me").string());
  const std::string args = "solve " + shellQuote(f.scenario.string()) + " --quiet --out ";
  expectRefused(f, f.run(args + shellQuote((f.tmp / "users/me").string()), {}, home), before, "is the home folder");
  expectRefused(f, f.run(args + shellQuote((f.tmp / "users").string()), {}, home), before,
                "is an ancestor of the home folder");
}

TEST(OutputFolders, ScenarioFolderIsRefusedEvenWhenItIsAPreviousOutput) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  const auto before = snapshot(f.tmp.path);
  expectRefused(f, f.solve(f.scenario.parent_path()), before, "is the folder of the input files");
  // A previous output holds scenario.yaml: solving that copy into its own folder is refused too.
  const fs::path out = f.tmp / "out";
  ASSERT_EQ(f.solve(out).code, 0);
  const auto before2 = snapshot(f.tmp.path);
  expectRefused(f,
                f.run("solve " + shellQuote((out / "scenario.yaml").string()) + " --quiet --out " + shellQuote(out.string())),
                before2, "is the folder of the input files");
}

TEST(OutputFolders, EveryWritingCommandRefusesBeforeWorking) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  fs::create_directories(f.tmp / "work");
  writeText(f.tmp / "work/sentinel.txt", "mine");
  const auto before = snapshot(f.tmp.path);
  const std::string s = shellQuote(f.scenario.string()), w = shellQuote((f.tmp / "work").string());
  for (const std::string& args :
       {"compare " + s + " --out " + w, "frontier " + s + " --out " + w, "scaling --intervals-scenario " + s + " --out " + w}) {
    const CliResult r = f.run(args);
    expectRefused(f, r, before, "is a folder that contacto did not write");
    EXPECT_EQ(r.out, "") << args;  // no table: nothing was solved
  }
  expectRefused(f, f.run("compare " + s + " --out " + shellQuote(f.scenario.parent_path().string())), before,
                "is the folder of the input files");
}

TEST(OutputFolders, EmptyOutNameIsRefused) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  const auto before = snapshot(f.tmp.path);
  const CliResult r = f.run("solve " + shellQuote(f.scenario.string()) + " --out ''");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--out: empty folder name"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(f.tmp.path), before);
}

TEST(OutputFolders, UnwritableParentIsRefusedBeforeSolving) {
  CONTACTO_REQUIRE_CLI();
  if (contacto::testing::runningAsRoot() && !contacto::testing::unprivilegedUserCanRunCli())
    GTEST_SKIP() << "the CLI runs as root here, and root writes anywhere";
  Fixture f;
  fs::create_directories(f.tmp / "locked");
  const auto before = snapshot(f.tmp.path);
  CliOptions o;
  o.unprivileged_in = &f.tmp;
  f.tmp.handToUnprivilegedUser();
  fs::permissions(f.tmp / "locked", fs::perms::owner_read | fs::perms::owner_exec);  // r-x: no writing in it
  const CliResult r = contacto::testing::runCli(
      "solve " + shellQuote(f.scenario.string()) + " --quiet --out " + shellQuote((f.tmp / "locked/out").string()), o);
  fs::permissions(f.tmp / "locked", fs::perms::owner_all);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("no permission to write in"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(f.tmp.path), before);
}

TEST(OutputFolders, FileSystemRootIsRefusedByTheValidation) {
  // Only validated (validateOutputFolder changes nothing on disk), never written: the CLI is never
  // pointed at a system path. The CLI tests above run the same function.
  try {
    contacto::validateOutputFolder("/");
    FAIL() << "/ accepted";
  } catch (const contacto::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is the file-system root"), std::string::npos) << e.what();
  }
}

TEST(OutputFolders, MotionCsvNeverOverwritesAndRefusesFoldersAndEmptyNames) {
  CONTACTO_REQUIRE_CLI();
  Fixture f;
  fs::create_directories(f.tmp / "folder");
  writeText(f.tmp / "existing.csv", "t,x\n0,1\n");
  const auto before = snapshot(f.tmp.path);
  const auto motion = [&](const std::string& csv) { return f.run("motion hrp2_lower_com --csv " + csv); };
  struct Case {
    std::string arg, message;
  };
  for (const Case& c : {Case{shellQuote((f.tmp / "folder").string()), "is a folder; choose a new file name"},
                        Case{shellQuote((f.tmp / "existing.csv").string()), "exists; choose a new file name, or delete it yourself"},
                        Case{"''", "--csv: empty file name"},
                        Case{shellQuote((f.tmp / "missing/m.csv").string()), "does not exist"}}) {
    const CliResult r = motion(c.arg);
    EXPECT_EQ(r.code, 2) << c.arg << ": " << r.all();
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.arg << ": " << r.err;
    EXPECT_EQ(r.out, "") << "refused after generating the motion";
    EXPECT_EQ(snapshot(f.tmp.path), before);
  }
}

}  // namespace
