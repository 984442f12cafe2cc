// contacto: command-line entry point. Sub-commands live in apps/cmd_*.cpp.
#include <malloc.h>

#include <exception>
#include <filesystem>
#include <iostream>
#include <map>

#include "command.hpp"
#include "contacto/core/error.hpp"

int main(int argc, char** argv) {
  using namespace contacto::cli;
  // glibc hands freed memory above 128 KB back to the kernel (and maps large blocks one by one), so
  // each phase of a solve paid the page faults of fresh memory again: the force problem allocates
  // and frees a few MB per phase. Keeping it in the process cut the flagship's report.json CPU
  // time from ~20 to ~9 ms (docs/benchmarks.md, "forces"). Tuning only: a failed call changes nothing.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  CLI::App app{"contacto: humanoid contact forces that satisfy Newton-Euler and friction at every instant"};
  app.require_subcommand(1);
  std::map<const CLI::App*, std::function<int()>> actions;
  for (const Command& c : commandRegistry()) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    actions[sub] = c.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitBadInput;
  }
  try {
    for (const auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const contacto::InputError& e) {
    std::cerr << "contacto: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    // A file of the user's that cannot be read (permissions, a path too long, a loop of links):
    // bad input, not a bug. Loaders say which field named it; this is the last net.
    std::cerr << "contacto: error: " << (e.path1().empty() ? "" : e.path1().string() + ": ") << e.code().message()
              << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "contacto: internal error: " << e.what() << "\n";
    return kExitError;
  }
  return kExitError;
}
