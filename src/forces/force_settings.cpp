#include "contacto/forces/force_settings.hpp"

#include <cmath>

#include "contacto/core/error.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto {

std::string toString(ContinuousStrategy strategy) {
  return strategy == ContinuousStrategy::Exchange ? "exchange" : "direct";
}

ContinuousStrategy parseStrategy(const std::string& name) {
  if (name == "exchange") return ContinuousStrategy::Exchange;
  if (name == "direct") return ContinuousStrategy::Direct;
  throw InputError("continuous strategy '" + name + "': expected one of exchange, direct");
}

void validate(const ForceProblemSettings& s) {
  if (s.force_degree < 1 || s.force_degree > BSpline::kMaxDegree)
    throw InputError("settings.force_degree = " + std::to_string(s.force_degree) + ": expected 1.." +
                     std::to_string(BSpline::kMaxDegree));
  if (s.force_control_points < s.force_degree + 1)
    throw InputError("settings.force_control_points = " + std::to_string(s.force_control_points) +
                     ": expected >= force_degree + 1 = " + std::to_string(s.force_degree + 1));
  if (!(s.max_interval_length > 0.0) || !std::isfinite(s.max_interval_length))
    throw InputError("settings.max_interval_length = " + std::to_string(s.max_interval_length) +
                     ": expected a finite value > 0 [s]");
  if (s.taylor_order < kMinTaylorOrder || s.taylor_order > kMaxTaylorOrder)
    throw InputError("settings.taylor_order = " + std::to_string(s.taylor_order) + ": expected " +
                     std::to_string(kMinTaylorOrder) + ".." + std::to_string(kMaxTaylorOrder));
  if (s.formulation == ConstraintFormulation::Sampled && (s.samples_per_interval < 1 || s.samples_per_interval > 1000))
    throw InputError("settings.samples_per_interval = " + std::to_string(s.samples_per_interval) +
                     ": expected 1..1000");
  if (!(s.regularization >= 0.0) || !std::isfinite(s.regularization))
    throw InputError("settings.regularization = " + std::to_string(s.regularization) +
                     ": expected a finite value >= 0");
  if (!(s.exchange_tolerance > 0.0) || !std::isfinite(s.exchange_tolerance))
    throw InputError("settings.exchange_tolerance = " + std::to_string(s.exchange_tolerance) +
                     ": expected a finite value > 0 [N]");
  if (s.max_exchange_rounds < 1 || s.max_exchange_rounds > 10000)
    throw InputError("settings.max_exchange_rounds = " + std::to_string(s.max_exchange_rounds) + ": expected 1..10000");
  if (!(s.constraint_margin >= 0.0) || !std::isfinite(s.constraint_margin))
    throw InputError("settings.constraint_margin = " + std::to_string(s.constraint_margin) +
                     ": expected a finite value >= 0 [N]");
  for (std::size_t i = 0; i < s.interval_boundaries.size(); ++i) {
    const double t = s.interval_boundaries[i];
    if (!std::isfinite(t) || (i > 0 && !(t > s.interval_boundaries[i - 1])))
      throw InputError("settings.interval_boundaries[" + std::to_string(i) + "] = " + std::to_string(t) +
                       ": expected finite, strictly increasing times");
  }
  if (s.interval_boundaries.size() == 1)
    throw InputError("settings.interval_boundaries: expected at least 2 times (or none for automatic intervals)");
}

}  // namespace contacto
