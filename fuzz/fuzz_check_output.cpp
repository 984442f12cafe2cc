// `contacto check`'s reader: an output folder of a real solve (made once, at start-up, in a private
// temporary folder) with one of its files replaced by the fuzzer's bytes; the first byte picks the
// file. checkOutputDirectory must end in a result (agrees / valid / problems) or an InputError.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "contacto/core/output_folder.hpp"
#include "contacto/forces/force_optimization.hpp"
#include "contacto/io/check_outputs.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "fuzz_common.hpp"

namespace {

namespace fs = std::filesystem;

const char* const kFiles[] = {"report.json", "solution.json", "forces.csv", "surface_forces.csv", "trajectory.csv"};

struct Workspace {
  fs::path root, out;
  Workspace() {
    std::string pattern = (fs::temp_directory_path() / "contacto_fuzz_check_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    root = pattern;
    // The shipped flagship with its data paths made absolute, solved once.
    std::ifstream in(fs::path(contacto::fuzz::dataDir()) / ".." / "examples" / "hrp2_double_support.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string data = contacto::fuzz::dataDir() + "/";
    for (std::string::size_type p; (p = text.find("../data/")) != std::string::npos;) text.replace(p, 8, data);
    // A small output (each check recomputes it): 100 Hz, no figures.
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"rate: 1000", "rate: 100"},
                                   std::pair<std::string, std::string>{"figures: true", "figures: false"}})
      if (const auto p = text.find(from); p != std::string::npos) text.replace(p, from.size(), to);
    std::ofstream(root / "s.yaml") << text;
    contacto::io::Scenario scenario = contacto::io::loadScenario(root / "s.yaml");
    scenario.output.figures = false;
    const contacto::io::ScenarioProblem problem = contacto::io::buildScenarioProblem(scenario);
    const contacto::ForceOptimizationResult result = contacto::optimizeForces(problem.input);
    contacto::io::SolveRun run;
    run.scenario = &scenario;
    run.problem = &problem;
    run.result = &result;
    run.times = contacto::io::outputTimes(problem.input.motion.t0(), problem.input.motion.t1(), scenario.output.rate);
    contacto::ForceEvaluator evaluator(problem.input, result.force_spline);
    run.dense = contacto::denseCheck(evaluator, problem.input, result, run.times);
    out = root / "out";
    contacto::io::writeSolveOutputs(out, run, "");
  }
  ~Workspace() {
    std::error_code ec;
    fs::remove_all(root, ec);  // the private folder this process made
  }
};

Workspace& workspace() {
  static Workspace w;
  return w;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Workspace& w = workspace();
  const fs::path file = w.out / kFiles[data[0] % std::size(kFiles)];
  const std::string original = slurp(file);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << contacto::fuzz::text(data + 1, size - 1);
  contacto::fuzz::expectOnlyInputErrors([&] { (void)contacto::io::checkOutputDirectory(w.out); });
  std::ofstream(file, std::ios::binary | std::ios::trunc) << original;
  return 0;
}
