// Against the installed package: load a scenario, solve it, check it densely. Exit 0 only if
// IPOPT solved it and the dense check (Newton-Euler residual, cone margins) passes.
#include <cstdio>

#include <contacto/io/scenario.hpp>
#include <contacto/io/scenario_problem.hpp>
#include <contacto/io/solve_outputs.hpp>

int main(int argc, char** argv) {
  using namespace contacto;
  if (argc != 2) return std::fprintf(stderr, "usage: package_solve SCENARIO.yaml\n"), 2;
  const io::Scenario scenario = io::loadScenario(argv[1]);
  const io::ScenarioProblem problem = io::buildScenarioProblem(scenario);
  const ForceOptimizationResult result = optimizeForces(problem.input);
  ForceEvaluator evaluator(problem.input, result.force_spline);
  const auto times = io::outputTimes(problem.input.motion.t0(), problem.input.motion.t1(), scenario.output.rate);
  const DenseCheck dense = denseCheck(evaluator, problem.input, result, times);
  const bool solved = result.solver.status == SolverStatus::Solved;
  const bool valid = io::denseCheckPasses(dense, problem.input.model->weight());
  std::printf("%s: %s, %d dense samples, min cone margin %.4g N, max FED residual %.3g: %s\n", scenario.name.c_str(),
              std::string(nlp::toString(result.solver.status)).c_str(), dense.samples, dense.min_cone_margin,
              dense.max_fed_residual, solved && valid ? "ok" : "FAILED");
  return solved && valid ? 0 : 1;
}
