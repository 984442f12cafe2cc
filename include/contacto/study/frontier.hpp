#pragma once
/// \file
/// Feasibility frontier of a formulation on a motion: by bisection, the smallest friction
/// coefficient mu (or the smallest scaling of the contact surfaces about their centroids) at which
/// IPOPT finds a solution, and whether that solution is truly feasible when checked densely.
/// Assumes feasibility is monotone in the parameter (true for the exact problem: a larger cone or a
/// larger support polygon contains the smaller one); each bisection step is a fresh solve.
#include <string>

#include "contacto/study/formulation_comparison.hpp"

namespace contacto::study {

enum class FrontierParameter {
  FrictionCoefficient,  ///< mu of every surface
  SurfaceScale          ///< every surface scaled about its centroid (ContactSet::scaled)
};

/// "mu", "scale".
const char* toString(FrontierParameter parameter);

struct FrontierSettings {
  FrontierParameter parameter = FrontierParameter::FrictionCoefficient;
  double lower = 0.05;     ///< bracket [lower, upper]
  double upper = 1.5;
  double tolerance = 0.01; ///< stop when upper - lower <= tolerance (absolute)
  double rate = 1000.0;    ///< dense check rate [Hz]
};

struct FrontierResult {
  FormulationCase formulation;
  FrontierParameter parameter = FrontierParameter::FrictionCoefficient;
  bool found = false;      ///< a solution exists at the bracket's upper end
  double value = 0.0;      ///< smallest parameter value solved (the final upper bracket)
  double infeasible_below = 0.0;  ///< largest value tried without a solution (lower bracket; NaN if none)
  int solves = 0;
  double time_s = 0.0;
  CaseOutcome at_value;    ///< the solve at `value`, densely checked
};

/// input with every surface's mu replaced (copy).
ForceOptimizationInput withFriction(const ForceOptimizationInput& input, double mu);
/// input with every surface scaled about its centroid by s (copy).
ForceOptimizationInput withSurfaceScale(const ForceOptimizationInput& input, double s);

/// Bisection as described above. InputError on a bad bracket or tolerance.
FrontierResult findFrontier(const ForceOptimizationInput& input, const FormulationCase& formulation,
                            const FrontierSettings& settings);

}  // namespace contacto::study
