#pragma once
/// \file
/// Cost of the force problem against its size: number of constraint intervals and of contact
/// points, per formulation. The interval count is set exactly by refitting the motion on a
/// uniform knot vector with `motion_spans` spans and using a force spline with as many spans, so
/// that the intervals are the spans subdivided into N / spans equal pieces.
#include <vector>

#include "contacto/study/formulation_comparison.hpp"

namespace contacto::study {

/// input with its motion refitted (least squares at 1 kHz samples of the original, same degree)
/// on `spans` uniform spans, the force spline given `spans` uniform spans too, and intervals set
/// to `intervals` equal pieces (intervals must be a multiple of spans). InputError otherwise.
ForceOptimizationInput withUniformIntervals(const ForceOptimizationInput& input, int spans, int intervals);

struct ScalingPoint {
  std::string problem;  ///< scenario name
  int contact_points = 0;
  int intervals = 0;
  FormulationCase formulation;
  SolverStatus status = SolverStatus::Error;
  int iterations = 0;
  int variables = 0, constraints = 0;
  double setup_time_s = 0.0, solve_time_s = 0.0;
  double time_per_iteration_s = 0.0;  ///< solve_time_s / max(iterations, 1)
};

/// Solves `input` (already resized) with `c` within `limits`; `repeats` solves, the minimum time
/// kept. A solve that ends unsolved is not repeated (its time measures the limit, not the problem).
ScalingPoint measureScaling(const ForceOptimizationInput& input, const std::string& problem,
                            const FormulationCase& c, int repeats = 1, const SolveLimits& limits = {});

/// Least-squares slope and intercept of y against x.
struct LinearFit {
  double slope = 0.0, intercept = 0.0, r2 = 0.0;
};
LinearFit fitLine(const std::vector<double>& x, const std::vector<double>& y);

/// Power law y = c x^p fitted by least squares on log y against log x: slope = exponent p
/// (1: linear growth), intercept = log c. InputError unless every x and y is > 0.
LinearFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace contacto::study
