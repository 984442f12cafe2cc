#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "contacto/core/atomic_file.hpp"

namespace fs = std::filesystem;
using contacto::writeDirectoryAtomically;
using contacto::writeFileAtomically;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
fs::path freshDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("contacto_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(AtomicFile, WritesAndReplaces) {
  const fs::path d = freshDir("atomic_ok");
  writeFileAtomically(d / "a.txt", [](std::ostream& o) { o << "one"; });
  writeFileAtomically(d / "a.txt", [](std::ostream& o) { o << "two"; });
  EXPECT_EQ(slurp(d / "a.txt"), "two");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);  // no temp left
  fs::remove_all(d);
}

TEST(AtomicFile, FailureLeavesPreviousContentAndNoTemporary) {
  const fs::path d = freshDir("atomic_fail");
  writeFileAtomically(d / "a.txt", [](std::ostream& o) { o << "old"; });
  EXPECT_THROW(writeFileAtomically(d / "a.txt",
                                   [](std::ostream& o) {
                                     o << "half";
                                     throw std::runtime_error("boom");
                                   }),
               std::runtime_error);
  EXPECT_EQ(slurp(d / "a.txt"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
  fs::remove_all(d);
}

TEST(AtomicDirectory, FailedFillLeavesNoDirectory) {
  const fs::path d = freshDir("atomic_dir");
  EXPECT_THROW(writeDirectoryAtomically(d / "out",
                                        [](const fs::path& tmp) {
                                          std::ofstream(tmp / "report.json") << "{}";
                                          throw std::runtime_error("solver exploded");
                                        }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "out"));
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 0);
  writeDirectoryAtomically(d / "out", [](const fs::path& tmp) { std::ofstream(tmp / "report.json") << "{}"; });
  EXPECT_TRUE(fs::exists(d / "out" / "report.json"));
  fs::remove_all(d);
}
