#pragma once
// Paths used by the io tests: the shipped examples/ and scripts/ folders (siblings of data/).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "testing/data.hpp"

namespace contacto::testing {

inline std::filesystem::path sourceRoot() { return std::filesystem::path(dataDir()).parent_path(); }
inline std::filesystem::path examplesDir() { return sourceRoot() / "examples"; }
inline std::filesystem::path scriptsDir() { return sourceRoot() / "scripts"; }

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh empty directory under the system temp folder, removed by the destructor.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() /
           ("contacto_io_" + tag + "_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace contacto::testing
