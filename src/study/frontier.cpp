// Bisection on mu or on the surface scale: smallest value with a solution, densely checked.
#include "contacto/study/frontier.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "contacto/core/error.hpp"

namespace contacto::study {

const char* toString(FrontierParameter parameter) {
  return parameter == FrontierParameter::FrictionCoefficient ? "mu" : "scale";
}

ForceOptimizationInput withFriction(const ForceOptimizationInput& input, double mu) {
  std::vector<ContactSurface> surfaces = input.contacts.surfaces();
  for (ContactSurface& s : surfaces) s.mu = mu;
  ForceOptimizationInput out = input;
  out.contacts = ContactSet(std::move(surfaces), input.contacts.root().name, "frontier (mu)");
  return out;
}

ForceOptimizationInput withSurfaceScale(const ForceOptimizationInput& input, double s) {
  ForceOptimizationInput out = input;
  out.contacts = input.contacts.scaled(s);
  return out;
}

FrontierResult findFrontier(const ForceOptimizationInput& input, const FormulationCase& formulation,
                            const FrontierSettings& settings) {
  if (!(settings.lower > 0.0) || !(settings.upper > settings.lower) || !std::isfinite(settings.upper))
    throw InputError(std::string("frontier: expected a bracket 0 < lower < upper for ") +
                     toString(settings.parameter) + ", got [" + std::to_string(settings.lower) + ", " +
                     std::to_string(settings.upper) + "]");
  if (!(settings.tolerance > 0.0)) throw InputError("frontier: tolerance must be > 0");
  const auto start = std::chrono::steady_clock::now();
  FrontierResult res;
  res.formulation = formulation;
  res.parameter = settings.parameter;
  res.infeasible_below = std::numeric_limits<double>::quiet_NaN();
  auto solveAt = [&](double v) {
    ++res.solves;
    const ForceOptimizationInput in = settings.parameter == FrontierParameter::FrictionCoefficient
                                          ? withFriction(input, v)
                                          : withSurfaceScale(input, v);
    return runCase(in, formulation, settings.rate);
  };
  double lo = settings.lower, hi = settings.upper;
  CaseOutcome at_hi = solveAt(hi);
  if (at_hi.solved()) {
    res.found = true;
    CaseOutcome at_lo = solveAt(lo);
    if (at_lo.solved()) {
      hi = lo;
      at_hi = at_lo;
    } else {
      res.infeasible_below = lo;
      while (hi - lo > settings.tolerance) {
        const double mid = 0.5 * (lo + hi);
        CaseOutcome at_mid = solveAt(mid);
        if (at_mid.solved()) {
          hi = mid;
          at_hi = std::move(at_mid);
        } else {
          lo = mid;
          res.infeasible_below = mid;
        }
      }
    }
  } else {
    res.infeasible_below = hi;
  }
  res.value = hi;
  res.at_value = std::move(at_hi);
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace contacto::study
