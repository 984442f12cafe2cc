// contacto: command-line entry point. Sub-commands live in apps/cmd_*.cpp.
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>

#include "command.hpp"
#include "contacto/core/error.hpp"

int main(int argc, char** argv) {
  using namespace contacto::cli;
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
