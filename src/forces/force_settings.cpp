#include "contacto/forces/force_settings.hpp"

#include <cmath>

#include "contacto/core/error.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto {

std::string toString(ConstraintFormulation formulation) {
  switch (formulation) {
    case ConstraintFormulation::ContinuousMin: return "continuous-min";
    case ConstraintFormulation::ContinuousCritical: return "continuous-critical";
    case ConstraintFormulation::Sampled: return "sampled";
    case ConstraintFormulation::Hull: return "hull";
  }
  return "unknown";
}

ConstraintFormulation parseFormulation(const std::string& name) {
  for (const auto f : {ConstraintFormulation::ContinuousMin, ConstraintFormulation::ContinuousCritical,
                       ConstraintFormulation::Sampled, ConstraintFormulation::Hull})
    if (toString(f) == name) return f;
  throw InputError("constraint formulation '" + name +
                   "': expected one of continuous-min, continuous-critical, sampled, hull");
}

std::string toString(ContinuousStrategy strategy) {
  return strategy == ContinuousStrategy::Exchange ? "exchange" : "direct";
}

ContinuousStrategy parseStrategy(const std::string& name) {
  if (name == "exchange") return ContinuousStrategy::Exchange;
  if (name == "direct") return ContinuousStrategy::Direct;
  throw InputError("continuous strategy '" + name + "': expected one of exchange, direct");
}

std::string toString(FrictionModel model) {
  return model == FrictionModel::ExactCone ? "exact-cone" : "pyramid";
}

FrictionModel parseFrictionModel(const std::string& name) {
  if (name == "exact-cone") return FrictionModel::ExactCone;
  if (name == "pyramid") return FrictionModel::Pyramid;
  throw InputError("friction model '" + name + "': expected one of exact-cone, pyramid");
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
  if (s.taylor_order < 3 || s.taylor_order > 7)
    throw InputError("settings.taylor_order = " + std::to_string(s.taylor_order) + ": expected 3..7");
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
