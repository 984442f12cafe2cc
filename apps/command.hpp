#pragma once
// Sub-command registry of the contacto CLI: each apps/cmd_<name>.cpp registers itself with a
// static CommandRegistrar, so adding a command touches no other file.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace contacto::cli {

/// Exit codes shared by every sub-command (documented in README.md).
enum ExitCode : int {
  kExitSolved = 0,          ///< success (for solve: IPOPT converged)
  kExitError = 1,           ///< unexpected internal error
  kExitBadInput = 2,        ///< bad file, field or argument
  kExitInfeasible = 3,      ///< the solver proved / detected infeasibility
  kExitIterationLimit = 4,  ///< iteration or time limit reached before convergence
  kExitSolverFailure = 5,   ///< any other solver failure (restoration failed, numerical trouble)
  kExitCheckFailed = 6,     ///< `contacto check`: the dense check found violations
};

struct Command {
  std::string name;
  std::string description;
  /// Adds options to `sub` and returns the action to run once parsed; the action returns an exit code.
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

inline std::vector<Command>& commandRegistry() {
  static std::vector<Command> registry;
  return registry;
}

struct CommandRegistrar {
  explicit CommandRegistrar(Command c) { commandRegistry().push_back(std::move(c)); }
};

}  // namespace contacto::cli
