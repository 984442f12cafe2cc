#pragma once
// Helpers of the viewer tests, on top of tests/testing (TempDir, the CLI runner).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "testing/cli.hpp"
#include "testing/data.hpp"
#include "testing/temp_dir.hpp"

namespace contacto::testing {

inline std::filesystem::path examplesDir() { return std::filesystem::path(dataDir()).parent_path() / "examples"; }

/// `contacto <args>` as the unprivileged user when root, free to write in `dir` only.
inline CliResult runCliIn(const TempDir& dir, const std::string& args) {
  CliOptions options;
  options.unprivileged_in = &dir;
  return runCli(args, options);
}

}  // namespace contacto::testing
