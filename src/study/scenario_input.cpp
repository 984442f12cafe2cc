#include "contacto/study/scenario_input.hpp"

#include "contacto/core/error.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"

namespace contacto::study {

StudyProblem loadStudyProblem(const std::filesystem::path& path) {
  const io::Scenario scenario = io::loadScenario(path);
  try {
    io::ScenarioProblem sp = io::buildScenarioProblem(scenario);
    return StudyProblem{scenario.name, scenario.path, std::move(sp.input), sp.motion_time_s};
  } catch (const NumericError& e) {
    throw InputError(scenario.path.string() + ": motion: " + e.what());
  }
}

}  // namespace contacto::study
