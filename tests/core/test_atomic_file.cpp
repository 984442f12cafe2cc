// Atomic files and output folders at the library level (the CLI cases: tests/io/test_output_folders.cpp).
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <gtest/gtest.h>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/output_folder.hpp"
#include "testing/temp_dir.hpp"

namespace fs = std::filesystem;
using contacto::InputError;
using contacto::kOutputMarkerName;
using contacto::OutputFolderState;
using contacto::validateOutputFolder;
using contacto::writeDirectoryAtomically;
using contacto::writeFileAtomically;
using contacto::testing::readText;
using contacto::testing::TempDir;
using contacto::testing::writeText;

namespace {

std::size_t entries(const fs::path& d) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
}

void writeOutput(const fs::path& dir, const std::string& content) {
  writeDirectoryAtomically(dir, {}, [&](const fs::path& tmp) { writeText(tmp / "report.json", content); });
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST(AtomicFile, WritesAndReplaces) {
  TempDir d("atomic_ok");
  writeFileAtomically(d / "a.txt", [](std::ostream& o) { o << "one"; });
  writeFileAtomically(d / "a.txt", [](std::ostream& o) { o << "two"; });
  EXPECT_EQ(readText(d / "a.txt"), "two");
  EXPECT_EQ(entries(d.path), 1u);  // no temp left
}

TEST(AtomicFile, FailureLeavesPreviousContentAndNoTemporary) {
  TempDir d("atomic_fail");
  writeFileAtomically(d / "a.txt", [](std::ostream& o) { o << "old"; });
  EXPECT_THROW(writeFileAtomically(d / "a.txt",
                                   [](std::ostream& o) {
                                     o << "half";
                                     throw std::runtime_error("boom");
                                   }),
               std::runtime_error);
  EXPECT_EQ(readText(d / "a.txt"), "old");
  EXPECT_EQ(entries(d.path), 1u);
}

TEST(AtomicFile, TemporaryNeverTakesAUsersFile) {
  // The old implementation wrote "<path>.tmp-<pid>" with truncation: a file of that name was lost.
  TempDir d("atomic_tmpname");
  const std::string pid_name = "a.txt.tmp-" + std::to_string(::getpid());
  writeText(d / pid_name, "mine");
  writeFileAtomically(d / "a.txt", [](std::ostream& o) { o << "new"; });
  EXPECT_EQ(readText(d / pid_name), "mine");
  EXPECT_EQ(entries(d.path), 2u);
}

TEST(AtomicFile, NewFileIsNeverOverwritten) {
  TempDir d("atomic_new");
  contacto::writeNewFileAtomically(d / "m.csv", "--csv", [](std::ostream& o) { o << "first"; });
  EXPECT_EQ(readText(d / "m.csv"), "first");
  const std::string msg =
      messageOf([&] { contacto::writeNewFileAtomically(d / "m.csv", "--csv", [](std::ostream& o) { o << "second"; }); });
  EXPECT_NE(msg.find("appeared while contacto was working"), std::string::npos) << msg;
  EXPECT_EQ(readText(d / "m.csv"), "first");
  EXPECT_EQ(entries(d.path), 1u);
}

TEST(OutputFolder, FailedFillLeavesNoFolderAndAPreviousOutputIntact) {
  TempDir d("atomic_dir");
  EXPECT_THROW(writeDirectoryAtomically(d / "out", {},
                                        [](const fs::path& tmp) {
                                          writeText(tmp / "report.json", "{}");
                                          throw std::runtime_error("solver exploded");
                                        }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "out"));
  EXPECT_EQ(entries(d.path), 0u);
  writeOutput(d / "out", "old");
  EXPECT_THROW(writeDirectoryAtomically(d / "out", {},
                                        [](const fs::path& tmp) {
                                          writeText(tmp / "report.json", "half");
                                          throw std::runtime_error("crash");
                                        }),
               std::runtime_error);
  EXPECT_EQ(readText(d / "out/report.json"), "old");
  EXPECT_EQ(entries(d.path), 1u);
  EXPECT_EQ(validateOutputFolder(d / "out"), OutputFolderState::PreviousOutput);
}

TEST(OutputFolder, MarkerIsWrittenFirstAndListsTheFiles) {
  TempDir d("atomic_marker");
  bool marker_first = false;
  writeDirectoryAtomically(d / "out", {}, [&](const fs::path& tmp) {
    marker_first = fs::is_regular_file(tmp / kOutputMarkerName) && entries(tmp) == 1;
    writeText(tmp / "b.csv", "b");
    writeText(tmp / "a.json", "a");
  });
  EXPECT_TRUE(marker_first);
  const std::string marker = readText(d / "out" / kOutputMarkerName);
  EXPECT_EQ(marker.rfind("contacto-output 1\n", 0), 0u);
  EXPECT_NE(marker.find("\nfile a.json\nfile b.csv\n"), std::string::npos) << marker;
  // A later output that writes fewer files replaces it completely.
  writeOutput(d / "out", "x");
  EXPECT_FALSE(fs::exists(d / "out/b.csv"));
  EXPECT_EQ(readText(d / "out/report.json"), "x");
  EXPECT_EQ(entries(d.path), 1u);
}

TEST(OutputFolder, FileAddedWhileWorkingIsNeverDeleted) {
  // The folder is validated again right before the swap: a file the user put into the previous
  // output during a long solve makes the write fail, and everything stays.
  TempDir d("atomic_race");
  writeOutput(d / "out", "old");
  const std::string msg = messageOf([&] {
    writeDirectoryAtomically(d / "out", {}, [&](const fs::path& tmp) {
      writeText(d / "out/notes.txt", "written during the solve");
      writeText(tmp / "report.json", "new");
    });
  });
  EXPECT_NE(msg.find("holds 'notes.txt', which contacto did not write"), std::string::npos) << msg;
  EXPECT_EQ(readText(d / "out/notes.txt"), "written during the solve");
  EXPECT_EQ(readText(d / "out/report.json"), "old");
  EXPECT_EQ(entries(d.path), 1u);
  // Likewise a missing folder that the user created and filled meanwhile.
  const std::string msg2 = messageOf([&] {
    writeDirectoryAtomically(d / "late", {}, [&](const fs::path& tmp) {
      fs::create_directories(d / "late");
      writeText(d / "late/mine.txt", "mine");
      writeText(tmp / "report.json", "new");
    });
  });
  EXPECT_NE(msg2.find("is a folder that contacto did not write"), std::string::npos) << msg2;
  EXPECT_EQ(readText(d / "late/mine.txt"), "mine");
  EXPECT_EQ(entries(d.path), 2u);
}

TEST(OutputFolder, ValidationNamesTheReasonAndChangesNothing) {
  TempDir d("atomic_rules");
  writeText(d / "file", "x");
  fs::create_directories(d / "full");
  writeText(d / "full/x", "x");
  contacto::OutputFolderRules rules;
  rules.option = "--out";
  rules.input_folders = {d / "inputs"};
  fs::create_directories(d / "inputs");
  const auto reason = [&](const fs::path& p) { return messageOf([&] { validateOutputFolder(p, rules); }); };
  EXPECT_NE(reason(d / "file").find("exists and is not a folder; choose a new folder, or delete it yourself"),
            std::string::npos);
  EXPECT_NE(reason(d / "full").find("is a folder that contacto did not write"), std::string::npos);
  EXPECT_NE(reason(d / "inputs").find("is the folder of the input files"), std::string::npos);
  EXPECT_NE(reason(d / "file/sub").find("is not a folder"), std::string::npos);
  EXPECT_NE(reason("").find("--out: empty folder name"), std::string::npos);
  EXPECT_NE(reason(d / std::string(5000, 'x')).find("a path of"), std::string::npos);
  EXPECT_EQ(validateOutputFolder(d / "new/deeper", rules), OutputFolderState::Missing);
  EXPECT_FALSE(fs::exists(d / "new"));
  EXPECT_EQ(entries(d.path), 3u);
}
