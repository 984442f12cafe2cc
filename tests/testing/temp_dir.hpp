#pragma once
// The one temporary folder of the tests: a fresh, uniquely named folder under the system temp
// folder (mkdtemp), removed with everything in it by the destructor. Tests write only there.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace contacto::testing {

/// uid / gid of the unprivileged user the tests run the CLI as when they are root (nobody / nogroup).
inline constexpr int kUnprivilegedId = 65534;

inline bool runningAsRoot() { return ::geteuid() == 0; }

class TempDir {
 public:
  explicit TempDir(const std::string& tag = "test") {
    std::string pattern = (std::filesystem::temp_directory_path() / ("contacto_" + tag + "_XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("TempDir: mkdtemp failed for " + pattern);
    path = pattern;
    // mkdtemp makes it private (0700); inputs kept here must be readable by the unprivileged user.
    ::chmod(path.c_str(), 0755);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::filesystem::path operator/(const std::string& name) const { return path / name; }

  /// Writes `text` to the file `name` in the folder; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path / name;
    std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
    return p.string();
  }

  /// When running as root: hands the folder and everything in it to the unprivileged user, so a
  /// CLI run as that user may write and delete there (and nowhere else).
  void handToUnprivilegedUser() const {
    if (!runningAsRoot()) return;
    if (::lchown(path.c_str(), kUnprivilegedId, kUnprivilegedId) != 0) return;
    for (const auto& e : std::filesystem::recursive_directory_iterator(path))
      if (::lchown(e.path().c_str(), kUnprivilegedId, kUnprivilegedId) != 0) continue;
  }

  std::filesystem::path path;
};

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace contacto::testing
