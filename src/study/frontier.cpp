// Bisection on mu or on the surface scale: smallest value with a solution, densely checked.
#include "contacto/study/frontier.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "contacto/core/error.hpp"
#include "contacto/forces/force_expansion.hpp"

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
                            const FrontierSettings& settings, const FrontierObserver& observer) {
  if (!(settings.lower > 0.0) || !(settings.upper > settings.lower) || !std::isfinite(settings.upper))
    throw InputError(std::string("frontier: expected a bracket 0 < lower < upper for ") +
                     toString(settings.parameter) + ", got [" + std::to_string(settings.lower) + ", " +
                     std::to_string(settings.upper) + "]");
  if (!(settings.tolerance > 0.0)) throw InputError("frontier: tolerance must be > 0");
  if (!(settings.relative_tolerance >= 0.0)) throw InputError("frontier: relative tolerance must be >= 0");
  const auto start = std::chrono::steady_clock::now();
  FrontierResult res;
  res.formulation = formulation;
  res.parameter = settings.parameter;
  res.infeasible_below = std::numeric_limits<double>::quiet_NaN();
  // Bisecting on mu leaves the motion's expansion unchanged: computed once for every step (a
  // surface scale moves the contact points, so each of its steps expands anew).
  ForceOptimizationInput shared = input;
  if (settings.parameter == FrontierParameter::FrictionCoefficient && input.model &&
      !(shared.expansion && shared.expansion->serves(shared)))
    shared.expansion = std::make_shared<const ForceExpansion>(input);
  auto solveAt = [&](double v) {
    ++res.solves;
    const ForceOptimizationInput in = settings.parameter == FrontierParameter::FrictionCoefficient
                                          ? withFriction(shared, v)
                                          : withSurfaceScale(input, v);
    CaseOutcome o = runCase(in, formulation, settings.rate, settings.limits);
    res.steps.push_back(
        {v, o.status, o.iterations, o.setup_time_s + o.solve_time_s, o.dense.min_cone_margin, o.dense.min_normal_force});
    if (observer) observer(v, o);
    return o;
  };
  if (settings.retries_below_upper < 0) throw InputError("frontier: retries_below_upper must be >= 0");
  double lo = settings.lower, hi = settings.upper;
  CaseOutcome at_hi = solveAt(hi);
  for (int retry = 0; retry < settings.retries_below_upper && !at_hi.solved(); ++retry) {
    hi = 0.5 * (hi + lo);  // arithmetic even when bisecting geometrically: "a little lower"
    if (hi - lo <= settings.tolerance) break;
    at_hi = solveAt(hi);
  }
  if (at_hi.solved()) {
    res.found = true;
    CaseOutcome at_lo = solveAt(lo);
    if (at_lo.solved()) {
      hi = lo;
      at_hi = at_lo;
    } else {
      res.infeasible_below = lo;
      const bool geometric = settings.relative_tolerance > 0.0;
      while (hi - lo > settings.tolerance && !(geometric && hi / lo - 1.0 <= settings.relative_tolerance)) {
        const double mid = geometric ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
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
    res.infeasible_below = settings.upper;
  }
  res.value = res.found ? hi : settings.upper;
  res.at_value = std::move(at_hi);
  for (const FrontierStep& step : res.steps)
    if (res.found && step.value > res.value && !nlp::isSolved(step.status)) res.non_monotone = true;
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace contacto::study
