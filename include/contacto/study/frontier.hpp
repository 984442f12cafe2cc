#pragma once
/// \file
/// Feasibility frontier of a formulation on a motion: by bisection, the smallest friction
/// coefficient mu (or the smallest scaling of the contact surfaces about their centroids) at which
/// IPOPT finds a solution, and whether that solution is truly feasible when checked densely.
/// Assumes feasibility is monotone in the parameter (true for the exact problem: a larger cone or a
/// larger support polygon contains the smaller one; not always true of IPOPT's success within an
/// iteration cap, which the result flags); each bisection step is a fresh, bounded solve.
#include <string>
#include <vector>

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
  /// > 0: bisect geometrically (mid = sqrt(lower upper)) and also stop when upper / lower - 1 <=
  /// relative_tolerance; for mu, whose frontier ranges from ~0.002 (static motions) to ~0.2 (sway).
  double relative_tolerance = 0.0;
  double rate = 1000.0;    ///< dense check rate [Hz]
  SolveLimits limits;      ///< every bisection solve is bounded (a solve at the limit counts as not solved)
  /// When the upper end is not solved, up to this many further values are tried, each halfway to
  /// `lower` ((v + lower) / 2, also when bisecting geometrically), before giving up: IPOPT's success is not monotone in mu on the
  /// sway motions (it can stall at a larger mu and converge at a smaller one).
  int retries_below_upper = 2;
};

/// One solve of a bisection.
struct FrontierStep {
  double value = 0.0;
  SolverStatus status = SolverStatus::Error;
  int iterations = 0;
  double time_s = 0.0;            ///< setup + solve (wall)
  double min_cone_margin = 0.0;   ///< dense check of the point IPOPT returned [N]
  double min_normal_force = 0.0;  ///< same [N]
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
  std::vector<FrontierStep> steps;  ///< every solve, in order (value, status, iterations, time)
  /// A value above `value` was tried and not solved: the solver's success was not monotone in the
  /// parameter, so `value` is the smallest solved value the search met, not a clean frontier.
  bool non_monotone = false;
};

/// input with every surface's mu replaced (copy).
ForceOptimizationInput withFriction(const ForceOptimizationInput& input, double mu);
/// input with every surface scaled about its centroid by s (copy).
ForceOptimizationInput withSurfaceScale(const ForceOptimizationInput& input, double s);

/// Called after every solve of a bisection with the parameter value tried and its outcome.
using FrontierObserver = std::function<void(double value, const CaseOutcome& outcome)>;

/// Bisection as described above. InputError on a bad bracket or tolerance.
FrontierResult findFrontier(const ForceOptimizationInput& input, const FormulationCase& formulation,
                            const FrontierSettings& settings, const FrontierObserver& observer = {});

}  // namespace contacto::study
