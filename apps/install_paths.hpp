#pragma once
// Where the CLI finds the shipped data and scripts: next to an installed executable
// (<prefix>/bin/contacto -> <prefix>/share/contacto/{data,scripts}, cmake/ContactoInstall.cmake),
// else in the source tree it was built from.
#include <filesystem>
#include <system_error>

namespace contacto::cli {

/// <prefix>/share/contacto when this executable runs from an installed <prefix>/bin, else empty.
inline std::filesystem::path installedShareDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::filesystem::path share = exe.parent_path().parent_path() / "share" / "contacto";
  return std::filesystem::is_directory(share / "data", ec) ? share : std::filesystem::path{};
}

inline std::filesystem::path shippedDataDir() {
  const std::filesystem::path share = installedShareDir();
  return share.empty() ? std::filesystem::path(CONTACTO_SOURCE_DATA_DIR) : share / "data";
}

inline std::filesystem::path shippedScriptsDir() {
  const std::filesystem::path share = installedShareDir();
  return share.empty() ? (std::filesystem::path(CONTACTO_SOURCE_DATA_DIR) / ".." / "scripts").lexically_normal()
                       : share / "scripts";
}

}  // namespace contacto::cli
