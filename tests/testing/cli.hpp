#pragma once
// The one runner of the built `contacto` binary in tests. Test executables that use it get
// CONTACTO_CLI_PATH from CMake when the CLI is built (-DCONTACTO_BUILD_APPS=ON); without it,
// CONTACTO_REQUIRE_CLI() skips the test.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "testing/data.hpp"
#include "testing/temp_dir.hpp"

namespace contacto::testing {

inline bool cliAvailable() {
#ifdef CONTACTO_CLI_PATH
  return true;
#else
  return false;
#endif
}

inline std::string cliPath() {
#ifdef CONTACTO_CLI_PATH
  return CONTACTO_CLI_PATH;
#else
  return "";
#endif
}

/// Single-quotes `s` for /bin/sh.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// True when the unprivileged user can run the CLI and read the shipped data (a checkout under a
/// private folder, e.g. /root, cannot be reached by it: the tests then run the CLI as themselves,
/// still only in their temporary folders, and say so once).
inline bool unprivilegedUserCanRunCli() {
  static const bool ok = [] {
    const std::string probe = "test -x " + shellQuote(cliPath()) + " && test -r " +
                              shellQuote(dataDir() + "/robots/hrp2/hrp2.urdf");
    const std::string cmd = "setpriv --reuid=" + std::to_string(kUnprivilegedId) + " --regid=" +
                            std::to_string(kUnprivilegedId) + " --clear-groups sh -c " + shellQuote(probe) +
                            " > /dev/null 2>&1";
    const bool can = std::system(cmd.c_str()) == 0;
    if (!can)
      std::fprintf(stderr, "testing: uid %d cannot reach %s or the data folder: the CLI runs as root\n",
                   kUnprivilegedId, cliPath().c_str());
    return can;
  }();
  return ok;
}

struct CliResult {
  int code = -1;     ///< exit code; -1 when killed by a signal (a crash)
  int signal = 0;    ///< the signal, when killed
  std::string out, err;
  std::string all() const { return out + err; }
};

struct CliOptions {
  /// As root: run as the unprivileged user (setpriv), after handing this folder to it. Every test
  /// that lets the CLI write or delete files sets it to its TempDir.
  const TempDir* unprivileged_in = nullptr;
  std::filesystem::path cwd;  ///< working folder of the run (empty: the test's own)
  std::string env;            ///< "NAME=value ..." (shell-quoted) set for the run only
};

/// Runs `contacto <args>` (args already shell-quoted where needed); captures exit code, stdout, stderr.
inline CliResult runCli(const std::string& args, const CliOptions& options = {}) {
  const TempDir capture("cli_capture");
  std::string prefix;
  if (options.unprivileged_in != nullptr) {
    options.unprivileged_in->handToUnprivilegedUser();
    if (runningAsRoot() && unprivilegedUserCanRunCli())
      prefix = "setpriv --reuid=" + std::to_string(kUnprivilegedId) + " --regid=" + std::to_string(kUnprivilegedId) +
               " --clear-groups ";
  }
  std::string cmd;
  if (!options.cwd.empty()) cmd = "cd " + shellQuote(options.cwd.string()) + " && ";
  if (!options.env.empty()) cmd += options.env + " ";
  cmd += prefix + shellQuote(cliPath()) + " " + args + " > " + shellQuote((capture / "out").string()) + " 2> " +
         shellQuote((capture / "err").string()) + " < /dev/null";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  // The shell reports a child killed by signal N as exit status 128 + N.
  if (WIFEXITED(raw)) {
    r.code = WEXITSTATUS(raw);
    if (r.code > 128) {
      r.signal = r.code - 128;
      r.code = -1;
    }
  }
  r.out = readText(capture / "out");
  r.err = readText(capture / "err");
  return r;
}

}  // namespace contacto::testing

/// Skips the current test when the CLI is not built.
#define CONTACTO_REQUIRE_CLI()                                                          \
  do {                                                                                  \
    if (!::contacto::testing::cliAvailable())                                           \
      GTEST_SKIP() << "the contacto CLI is not built (-DCONTACTO_BUILD_APPS=OFF)";      \
  } while (0)
