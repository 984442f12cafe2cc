// `contacto check DIR`: recomputes the dense check of a `contacto solve` output from its files
// (io/check_outputs.hpp) and prints a table. Exit codes: 0 consistent and valid, 6 violations or
// disagreement, 2 bad or missing files.
#include <cstdio>
#include <memory>
#include <string>

#include "command.hpp"
#include "contacto/io/check_outputs.hpp"

namespace contacto::cli {
namespace {

int runCheck(const std::string& dir) {
  const io::OutputCheck c = io::checkOutputDirectory(dir);
  std::printf("%s", io::formatCheckTable(c).c_str());
  if (c.agrees && c.valid) {
    std::printf("check passed: the files agree with the recomputation and satisfy the dense check\n");
    return kExitSolved;
  }
  std::printf("check FAILED (%s%s%s):\n", c.agrees ? "" : "files disagree with the recomputation",
              !c.agrees && !c.valid ? "; " : "", c.valid ? "" : "violations");
  for (const auto& p : c.problems) std::printf("  - %s\n", p.c_str());
  return kExitCheckFailed;
}

const CommandRegistrar registrar{Command{
    "check", "Recompute and verify the dense check of a `contacto solve` output directory",
    [](CLI::App& sub) -> std::function<int()> {
      auto dir = std::make_shared<std::string>();
      sub.add_option("dir", *dir, "Output directory written by `contacto solve`")->required();
      return [dir] { return runCheck(*dir); };
    }}};

}  // namespace
}  // namespace contacto::cli
