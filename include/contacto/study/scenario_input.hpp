#pragma once
/// \file
/// A scenario file turned into the force problem the studies vary (formulation, mu, scale, sizes).
#include <filesystem>
#include <string>

#include "contacto/forces/force_optimization.hpp"

namespace contacto::study {

struct StudyProblem {
  std::string name;          ///< the scenario's name
  std::filesystem::path path;
  ForceOptimizationInput input;
  double motion_time_s = 0.0;  ///< time spent generating / fitting the motion
};

/// io::loadScenario + io::buildScenarioProblem. A motion the generator cannot build (NumericError)
/// becomes an InputError naming the scenario file.
StudyProblem loadStudyProblem(const std::filesystem::path& scenario);

}  // namespace contacto::study
